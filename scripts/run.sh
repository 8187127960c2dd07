#!/usr/bin/env bash
# Installs what is missing, builds, and runs `aamopt ARGS`. With no arguments
# it runs the default job on the bundled sample scene (data/spec/boxes.aam).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh" >&2
aamopt="$root/build/aamopt"

if (($# > 0)); then
  exec "$aamopt" "$@"
fi

# The default job: describe the sample scene, then round-trip it through the
# binary encoding and back, and check nothing changed.
sample="$root/data/spec/boxes.aam"
out="$root/build/sample-job"
mkdir -p "$out"
echo "== aamopt info $sample"
"$aamopt" info "$sample"
echo
echo "== aamopt convert (text -> binary -> text)"
"$aamopt" convert "$sample" "$out/boxes.bin.aam" --binary
"$aamopt" convert "$out/boxes.bin.aam" "$out/boxes.aam"
"$aamopt" convert "$sample" "$out/boxes.direct.aam"
if cmp -s "$out/boxes.aam" "$out/boxes.direct.aam"; then
  echo "round trip: $out/boxes.aam is identical byte for byte to a direct rewrite"
else
  echo "round trip: MISMATCH between $out/boxes.aam and $out/boxes.direct.aam" >&2
  exit 1
fi
ls -l "$sample" "$out/boxes.bin.aam" "$out/boxes.aam" | awk '{print "  " $5 " bytes  " $9}'
