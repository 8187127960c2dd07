#!/usr/bin/env bash
# The simplification benchmark in one command: builds bench_simplify, makes
# the peers' virtualenv (bench/.venv, from bench/peers/requirements.txt),
# runs PyMeshLab and fast-simplification (bench/peers/simplify_peers.py),
# then bench_simplify, which times our simplifier and meshoptimizer, measures
# every output (the peers' too) with aam_measure and prints the one table.
# See bench/README.md, "bench_simplify".
#
# usage: bench/simplify_peers.sh [--build DIR] [--out DIR] [--meshes a,b] [--targets r,s]
#                                [--repeat R] [--python PY] [-- more bench_simplify options]
#   --build DIR   CMake build directory (default: build/ of the checkout; configured if needed)
#   --out DIR     outputs, manifest and table.csv (default: DIR/simplify_results under the build)
#   --meshes      among bunny,nefertiti,igea (default all)
#   --targets     ratios (default 0.1,0.01)
#   --repeat R    timed runs per row, all tools (default: 3 for the peers, 5 for ours and meshoptimizer)
#   --python PY   the interpreter that makes the virtualenv (default python3)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build="$root/build"
out=""
python=python3
peer_args=()
bench_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --meshes|--targets) peer_args+=("$1" "$2"); bench_args+=("$1" "$2"); shift 2 ;;
    --repeat) peer_args+=("$1" "$2"); bench_args+=("$1" "$2" --filter-repeat "$2"); shift 2 ;;
    --python) python=$2; shift 2 ;;
    --) shift; bench_args+=("$@"); break ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "simplify_peers.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$build/simplify_results}

# 1. bench_simplify (Release unless the build directory says otherwise).
if [ ! -f "$build/build.ninja" ] && [ ! -f "$build/Makefile" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" --target bench_simplify -j "${JOBS:-2}"

# 2. The peers' virtualenv, remade when the pins change.
venv="$root/bench/.venv"
req="$here/peers/requirements.txt"
if [ ! -x "$venv/bin/python" ] || ! cmp -s "$req" "$venv/.requirements"; then
  "$python" -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r "$req"
  cp "$req" "$venv/.requirements"
fi

# 3. The peers, then our rows and the table. One thread each.
mkdir -p "$out"
echo "load average before the peers: $(cut -d' ' -f1-3 /proc/loadavg)"
OMP_NUM_THREADS=1 "$venv/bin/python" "$here/peers/simplify_peers.py" --out "$out" \
  --manifest "$out/peers.csv" ${peer_args[@]+"${peer_args[@]}"}
"$build/bench_simplify" --out "$out" --peers "$out/peers.csv" --csv "$out/table.csv" \
  ${bench_args[@]+"${bench_args[@]}"}
