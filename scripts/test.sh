#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest). When clang
# is present it also builds the fuzz target with ASan+UBSan, replays its
# corpus and fuzzes the reader for AAM_FUZZ_SECONDS (default 60).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
(cd "$root/build" && ctest --output-on-failure --parallel "$(nproc)")

if command -v clang++ >/dev/null 2>&1; then
  "$root/scripts/fuzz.sh" "${AAM_FUZZ_SECONDS:-60}"
else
  echo "test: clang++ not found, skipping the fuzz stage" >&2
fi
