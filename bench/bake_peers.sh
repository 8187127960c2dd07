#!/usr/bin/env bash
# The baking benchmark beside Blender's Cycles, in one command: installs
# Blender (Debian's blender 3.4, a benchmark peer, not a dependency) when it
# is missing, builds aamopt and bench_bake, writes bench_bake's scene (the
# bundled cow on a ground plane with four boxes), bakes it with aamopt at
# each sample count, exports the lightmap UVs aamopt made (with the normals
# it shades with) as OBJ, and bakes the same scene into the same UVs and
# resolution with Cycles (CPU, 2 threads, the direct light of a sun and a
# uniform sky, shadowed: aamopt's "AO + one sun"). Every bake is measured
# three ways: RMS difference to Cycles' converged bake, RMS difference to
# aamopt's converged bake, and the median difference to the texel's
# definition evaluated by independent ray casts (Blender's mathutils BVH)
# at points on the flat objects. Prints one table.
# See bench/README.md, "bench_bake and bake_peers.sh".
#
# usage: bench/bake_peers.sh [--build DIR] [--out DIR] [--resolution N] [--samples a,b] [--reference N]
#   --build DIR      CMake build directory (default: build/ of the checkout)
#   --out DIR        scene, bakes and table.txt (default: DIR/bake_results under the build)
#   --resolution N   lightmap size (default 512)
#   --samples a,b    per-texel sample counts compared (default 16,64,256): aamopt's --ao, with
#                    as many sub-samples (up to 8 x 8), and Cycles' samples
#   --reference N    samples of both converged references (default 4096)
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build="$root/build"
out=""
resolution=512
samples="16,64,256"
reference=4096
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --resolution) resolution=$2; shift 2 ;;
    --samples) samples=$2; shift 2 ;;
    --reference) reference=$2; shift 2 ;;
    -h|--help) sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bake_peers.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
out=${out:-$build/bake_results}
mkdir -p "$out"

if ! command -v blender >/dev/null; then
  echo "bake_peers.sh: installing Blender (the peer) ..." >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends blender >/dev/null
fi
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target aamopt aamopt_filter_core bench_bake >&2

sun_dir="0.3,-0.5,0.8"
sun_e=1
sky="0.3,0.35,0.4"
aamopt="$build/aamopt"
script="$here/peers/cycles_bake.py"
blender_run() { blender -b --factory-startup --python "$script" -- "$@" 2>/dev/null | grep '^{'; }
field() { python3 -c "import json,sys; d=json.loads(sys.argv[1]); print(eval(sys.argv[2]))" "$@"; }
bake_ours() { # NAME AO SUBSAMPLES [more flags]
  local name=$1 ao=$2 sub=$3
  shift 3
  "$aamopt" bake "$out/scene.aam" -o "$out/$name.aam" --uv generate --resolution "$resolution" --ao "$ao" \
    --samples "$sub" --sun "$sun_dir:$sun_e" --sky "$sky" --hdr --json "$out/$name.json" -q "$@"
}

# aamopt's seconds: the whole bake, and (in parentheses) without making the
# UVs, which Cycles is given.
ours_seconds() {
  python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['timing']; uv=sum(p['seconds'] for p in t['phases'] if p['phase'] in ('setup', 'uv')); print('%.2f (%.2f)' % (t['seconds'], t['seconds'] - uv))" "$out/$1.json"
}

"$build/bench_bake" --write-scene "$out/scene.aam"
IFS=, read -r -a counts <<<"$samples"

# aamopt: the UVs depend on the geometry and the resolution only, so every
# bake has the same layout. No denoiser in the compared rows (Cycles' is
# off too); one more row with it at the middle count.
# Sub-samples: as many positions per texel as Cycles takes samples (each
# Cycles sample is a new point in the texel with its own shadow ray), up to
# aamopt's 8 x 8.
sub_for() { python3 -c "import math,sys; print(max(1, min(8, int(math.isqrt(int(sys.argv[1]))))))" "$1"; }
for n in "${counts[@]}"; do bake_ours "aamopt_$n" "$n" "$(sub_for "$n")" --no-denoise; done
mid=${counts[$((${#counts[@]} / 2))]}
bake_ours "aamopt_${mid}_denoised" "$mid" "$(sub_for "$mid")"
echo "bake_peers.sh: aamopt reference at $reference rays ..." >&2
bake_ours aamopt_ref "$reference" 8 --no-denoise
"$build/bench_bake" --resolution "$resolution" --export-obj "$out/aamopt_ref.aam" "$out/scene.obj"

echo "bake_peers.sh: Cycles reference at $reference samples (this takes a while) ..." >&2
cycles_ref=$(blender_run bake "$out/scene.obj" "$out/cycles_ref.f32" "$resolution" "$reference" "$sun_dir" "$sun_e" "$sky")
for n in "${counts[@]}"; do
  blender_run bake "$out/scene.obj" "$out/cycles_$n.f32" "$resolution" "$n" "$sun_dir" "$sun_e" "$sky" >"$out/cycles_$n.json"
done

rows=() pages=()
for n in "${counts[@]}"; do
  rows+=("aamopt bake|$n|$(ours_seconds "aamopt_$n")")
  pages+=("$out/aamopt_${n}_lm0.hdr")
  rows+=("Cycles bake (CPU)|$n|$(field "$(cat "$out/cycles_$n.json")" "'%.2f (%.2f)' % (d['seconds'], d['seconds'])")")
  pages+=("$out/cycles_$n.f32")
done
rows+=("aamopt bake, denoised|$mid|$(ours_seconds "aamopt_${mid}_denoised")")
pages+=("$out/aamopt_${mid}_denoised_lm0.hdr")
rows+=("aamopt reference|$reference|$(ours_seconds aamopt_ref)")
pages+=("$out/aamopt_ref_lm0.hdr")
rows+=("Cycles reference|$reference|$(field "$cycles_ref" "'%.2f (%.2f)' % (d['seconds'], d['seconds'])")")
pages+=("$out/cycles_ref.f32")

mask="$out/scene.obj.mask.png"
vs_cycles=$(blender_run compare "$out/cycles_ref.f32" "$mask" "$out/cycles_ref.f32" "${pages[@]}")
vs_ours=$(blender_run compare "$out/aamopt_ref_lm0.hdr" "$mask" "$out/cycles_ref.f32" "${pages[@]}")
vs_def=$(blender_run referee "$out/scene.obj" "$sun_dir" "$sun_e" "$sky" 400 "${pages[@]}")

{
  echo "bake_peers: bench_bake's scene ($(field "$(cat "$out/aamopt_ref.json")" "d['input']['triangle_count']") triangles), ${resolution}x${resolution} texels, sun $sun_dir:$sun_e + sky $sky, 2 threads each; load average $(cut -d' ' -f1-3 /proc/loadavg)"
  printf "%-24s %8s %14s %14s %14s %16s\n" "tool" "samples" "seconds" "RMS vs Cycles" "RMS vs aamopt" "vs definition" "" "" "(w/o UVs)" "reference" "reference" "(median, 400 pts)"
  for i in "${!rows[@]}"; do
    IFS='|' read -r tool n seconds <<<"${rows[$i]}"
    printf "%-24s %8s %14s %14.4f %14.4f %16.4f\n" "$tool" "$n" "$seconds" \
      "$(field "$vs_cycles" "d['rms'][$i]")" "$(field "$vs_ours" "d['rms'][$i]")" "$(field "$vs_def" "d['median_abs'][$i]")"
  done
  echo "speed at equal samples, Cycles seconds / aamopt seconds (whole bake; without making the UVs):"
  for n in "${counts[@]}"; do
    echo "  $n: $(python3 -c "import json; t=json.load(open('$out/aamopt_$n.json'))['timing']; a=t['seconds']; uv=sum(p['seconds'] for p in t['phases'] if p['phase'] in ('setup','uv')); c=json.load(open('$out/cycles_$n.json'))['seconds']; print('%.1fx; %.1fx' % (c / a, c / (a - uv)))")"
  done
  echo "(seconds: aamopt's whole bake from its report, UVs included; Cycles' bake call alone. RMS: linear"
  echo " irradiance over the texels whose centre lies inside a triangle and that see some light; mean there"
  echo " $(field "$vs_cycles" "round(d['reference_mean'], 3)"). vs definition: |texel - (E max(0,n.l) V + sky A)|"
  echo " at seeded points on the ground and the boxes, V and A from independent ray casts.)"
} | tee "$out/table.txt"
