#!/usr/bin/env bash
# The lightmap atlas beside xatlas, in one command: builds aamopt and
# bench_atlas, makes a virtualenv (bench/.venv-atlas) with the pinned
# python-xatlas of bench/peers/atlas_requirements.txt, converts every real
# exporter file (../shared/data/aam-real, or $AAM_SHARED_DIR) to OBJ with its
# smoothing-group normals, and prints one table: per file, the charts, pages,
# fill and L2 stretch of aamopt's atlas and of xatlas', and their times.
# See bench/README.md, "bench_atlas and atlas_peers.sh".
#
# usage: bench/atlas_peers.sh [--build DIR] [--resolution N]
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build="$root/build"
resolution=1024
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --resolution) resolution=$2; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "atlas_peers.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
shared=${AAM_SHARED_DIR:-$root/../shared}
if [ ! -d "$shared/data/aam-real" ]; then
  echo "atlas_peers.sh: the real files ($shared/data/aam-real) are absent; set AAM_SHARED_DIR" >&2
  exit 1
fi
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target aamopt aamopt_filter_core bench_atlas >&2

venv="$here/.venv-atlas"
requirements="$here/peers/atlas_requirements.txt"
if ! cmp -s "$requirements" "$venv/requirements.txt" 2>/dev/null; then
  echo "atlas_peers.sh: making $venv ..." >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q -r "$requirements"
  cp "$requirements" "$venv/requirements.txt"
fi

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
objs=()
for f in "$shared"/data/aam-real/*; do
  name=$(basename "${f%.*}")
  "$build/aamopt" convert "$f" "$out/$name.obj" -q
  objs+=("$out/$name.obj")
done
"$build/bench_atlas" --per-file "$resolution" >"$out/ours.csv"
"$venv/bin/python" "$here/peers/xatlas_atlas.py" "$resolution" 2 "${objs[@]}" >"$out/xatlas.csv"

python3 - "$out/ours.csv" "$out/xatlas.csv" <<'PY'
import sys
def rows(path):
    head, out = [], {}
    for line in open(path):
        if line.startswith("#"):
            head.append(line.strip("# \n"))
            continue
        f = line.strip().split(",")
        out[f[0]] = f[1:]
    return head, out
ha, a = rows(sys.argv[1])
hb, b = rows(sys.argv[2])
print("atlas_peers: " + "; ".join(ha + hb))
print("%-20s %6s | %7s %5s %6s %7s %7s | %7s %5s %6s %7s %7s" % ("file", "tris", "charts", "pages", "fill", "L2", "s",
      "charts", "pages", "fill", "L2", "s"))
print("%-20s %6s | %-38s | %-38s" % ("", "", "aamopt", "xatlas"))
sa = sb = la = lb = 0.0
for name in a:
    x, y = a[name], b.get(name)
    if not y:
        continue
    print("%-20s %6s | %7s %5s %5.1f%% %7.4f %7.3f | %7s %5s %5.1f%% %7.4f %7.3f" % (name, x[0], x[1], x[2],
          100 * float(x[3]), float(x[4]), float(x[5]), y[1], y[2], 100 * float(y[3]), float(y[4]), float(y[5])))
    sa += float(x[3]); sb += float(y[3]); la = max(la, float(x[4])); lb = max(lb, float(y[4]))
n = len(a)
print("mean fill: aamopt %.1f %%, xatlas %.1f %%; worst L2 stretch: aamopt %.4f, xatlas %.4f" % (100 * sa / n, 100 * sb / n, la, lb))
print("(fill: each tool's own measure: aamopt's texels a triangle touches, conservatively; xatlas' utilization.")
print(" L2: Sander's stretch, scale-free; aamopt's from its AtlasStats, xatlas' computed by the script from its UVs.)")
PY
