#!/usr/bin/env bash
# The glTF size and speed benchmark beside glTF-Transform, draco_transcoder
# and gltfpack, in one command: installs the peers when missing (npm ci of
# bench/peers/gltf: @gltf-transform/cli and gltfpack, pinned by its
# package-lock.json; Debian's draco for draco_transcoder), builds aamopt,
# converts the scans (bunny, nefertiti, igea from shared/data/raw) to AAM,
# takes every real file (shared/data/aam-real) as it is, writes aamopt's
# plain .glb of each (the peers' input, so that everybody compresses the same
# mesh), encodes with aamopt --draco / --meshopt and the peers at the same
# bits, times every encode as the best of 3 whole-process runs (wall time,
# process start included, for every tool), decodes every output with
# aamopt's glTF reader (`aamopt compare ORIGINAL.aam OUTPUT`) and prints one
# table (bench/peers/gltf_peers.py). See bench/README.md, "gltf_peers.sh".
#
# usage: bench/gltf_peers.sh [--build DIR] [--out DIR] [--data DIR] [--repeat N] [--meshes a,b]
#   --build DIR    CMake build directory (default: build/ of the checkout; configured if needed)
#   --out DIR      the .aam/.glb files, results.json and table.md (default: DIR/gltf_results under the build)
#   --data DIR     the shared data directory with raw/ and aam-real/ (default: ../shared/data beside
#                  the checkout, else /work/shared/data)
#   --repeat N     timed runs per encode, best kept (default 3)
#   --meshes a,b   only these (scan names or real file names without extension)
#   --no-build     use the aamopt already in the build directory
# Environment: BUILD_LOCK=FILE runs the build under flock FILE (a shared build directory).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build="$root/build"
out=""
data=""
repeat=3
meshes=""
do_build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --meshes) meshes=$2; shift 2 ;;
    --no-build) do_build=0; shift ;;
    -h|--help) sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "gltf_peers.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$build/gltf_results}
if [ -z "$data" ]; then
  data="$(dirname "$root")/shared/data"
  [ -d "$data/raw" ] || data=/work/shared/data
fi

# 1. The peers. npm packages from the committed lock (reinstalled when it
#    changes); Debian's draco (draco_transcoder 1.5.5 on Debian 13).
peers="$here/peers/gltf"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "gltf_peers.sh: node and npm are needed (Debian: apt-get install nodejs npm)" >&2
  exit 1
fi
if [ ! -x "$peers/node_modules/.bin/gltf-transform" ] || ! cmp -s "$peers/package-lock.json" "$peers/node_modules/.aamopt-lock"; then
  echo "gltf_peers.sh: installing the npm peers (npm ci in bench/peers/gltf) ..." >&2
  (cd "$peers" && npm ci --no-audit --no-fund --loglevel=error >&2)
  cp "$peers/package-lock.json" "$peers/node_modules/.aamopt-lock"
fi
if ! command -v draco_transcoder >/dev/null; then
  echo "gltf_peers.sh: installing Debian's draco (draco_transcoder) ..." >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends draco >/dev/null
fi

# 2. aamopt (Release unless the build directory says otherwise).
if [ "$do_build" = 1 ]; then
  if [ ! -f "$build/build.ninja" ] && [ ! -f "$build/Makefile" ]; then
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >&2
  fi
  ${BUILD_LOCK:+flock "$BUILD_LOCK"} cmake --build "$build" --target aamopt aamopt_filter_core -j "${JOBS:-2}" >&2
fi

# 3. The runs and the table.
mkdir -p "$out"
python3 "$here/peers/gltf_peers.py" --aamopt "$build/aamopt" --peers "$peers" \
  --raw "$data/raw" --real "$data/aam-real" --out "$out" --repeat "$repeat" \
  ${meshes:+--meshes "$meshes"} | tee "$out/table.md"
