#!/usr/bin/env bash
# Installs what is missing, builds, and runs `aamopt ARGS`. With no arguments
# it runs the default job on the bundled sample scene (see below).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh" >&2
aamopt="$root/build/aamopt"

if (($# > 0)); then
  exec "$aamopt" "$@"
fi

# The default job, on the bundled sample scene: describe it, optimize it for
# XVR with the render-ready pipeline (cleanup, weld, normals, split, reorder),
# check the result, and show that a text -> binary -> text round trip of it is
# exact; bake its lighting map (a sun, a sky, one bounce) and render it before
# and after; then an LOD chain of the spot sample.
sample="$root/data/spec/boxes.aam"
pipeline="$root/data/pipelines/render-ready.json"
out="$root/build/sample-job"
mkdir -p "$out"
echo "== aamopt info $sample"
"$aamopt" info "$sample"
echo
echo "== aamopt run $pipeline"
"$aamopt" run "$pipeline" "$sample" -o "$out/boxes.aam" --text --json "$out/report.json"
echo
echo "== aamopt validate (the optimized file)"
"$aamopt" validate "$out/boxes.aam"
echo
echo "== round trip text -> binary -> text"
"$aamopt" convert "$out/boxes.aam" "$out/boxes.bin.aam" --binary -q
"$aamopt" convert "$out/boxes.bin.aam" "$out/boxes.again.aam" -q
if cmp -s "$out/boxes.aam" "$out/boxes.again.aam"; then
  echo "identical byte for byte: $out/boxes.again.aam"
else
  echo "round trip: MISMATCH between $out/boxes.aam and $out/boxes.again.aam" >&2
  exit 1
fi
echo "report: $out/report.json"
echo
echo "== aamopt bake $sample (a low sun from the front left, a blue-grey sky, one bounce)"
"$aamopt" bake "$sample" -o "$out/boxes_lit.aam" --resolution 512 --sun=-0.6,-0.4,0.45:1 \
  --sky 0.2,0.23,0.3 --bounces 1 --json "$out/bake.json"
"$aamopt" validate --strict "$out/boxes_lit.aam"
echo
echo "== aamopt render, before and after"
"$aamopt" render "$sample" -o "$out/boxes_before.png" --size 800x600 --view=-35,30 --supersample --no-lightmap
"$aamopt" render "$out/boxes_lit.aam" -o "$out/boxes_after.png" --size 800x600 --view=-35,30 --supersample
echo "bake report: $out/bake.json"
echo
spot="$root/data/samples/spot.aam"
echo "== aamopt optimize $spot --simplify 0.5,0.25,0.1 (an LOD chain, each level measured against the input)"
"$aamopt" optimize "$spot" -o "$out/spot.aam" --simplify 0.5,0.25,0.1 --normals --reorder --compare
