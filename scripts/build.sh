#!/usr/bin/env bash
# Configures (once) and builds aamopt in Release into build/; incremental on
# later calls. Extra arguments go to the build tool (e.g. a target name).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AAM_BUILD_DIR:-$root/build}"
jobs="${AAM_JOBS:-$(nproc)}"

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --parallel "$jobs" -- "$@"
