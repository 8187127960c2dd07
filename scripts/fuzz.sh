#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]
#
# Builds the libFuzzer targets (fuzz/CMakeLists.txt: the AAM reader, the
# PLY/OFF and OBJ/STL readers, pipeline files) with clang, ASan and UBSan in
# build-fuzz/, replays their committed corpora (ctest -L fuzz), then fuzzes
# for SECONDS in all (default 60; half to the AAM reader, the rest shared by
# the others) with one worker. Exits non-zero and prints the input path on
# any finding (crash, sanitizer report, timeout, out-of-memory, or a broken
# promise, see each target's header).
#
# Environment: AAM_FUZZ_BUILD_DIR (default build-fuzz), AAM_JOBS (build
# parallelism, default 2: the machines are shared), AAM_SHARED_DIR (holds
# data/aam-real, used as extra seeds when present; default ../shared).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${AAM_FUZZ_BUILD_DIR:-$root/build-fuzz}"
jobs="${AAM_JOBS:-2}"
shared="${AAM_SHARED_DIR:-$root/../shared}"

if ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh [SECONDS]" >&2
  exit 2
fi

# Installs clang and libclang-rt (libFuzzer, sanitizer runtimes) if missing;
# a no-op when everything is there.
"$root/scripts/setup.sh"

# A separate build dir: every object in it is instrumented, and the tests and
# benchmarks are off so the build stays short. The replay test is defined in
# fuzz/CMakeLists.txt, so it exists here anyway.
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DAAM_FUZZ=ON -DAAM_BUILD_TESTS=OFF -DAAM_BUILD_BENCH=OFF \
    "-DAAM_SHARED_DIR=$shared" >/dev/null
fi
cmake --build "$build" --parallel "$jobs" --target fuzz_reader fuzz_ply_off fuzz_obj_stl fuzz_pipeline fuzz_gltf

echo "fuzz: replaying the corpus under ASan+UBSan" >&2
# note: the test lives in the fuzz/ subdirectory, which calls enable_testing()
# itself (the top level only does with AAM_BUILD_TESTS=ON).
ctest --test-dir "$build/fuzz" -L fuzz --output-on-failure

if [ "$seconds" -eq 0 ]; then exit 0; fi

# fuzz_one TARGET SECONDS DICT SEED_DIR...: new inputs go to a scratch
# corpus (the first directory); the committed seeds and the real files are
# read-only seeds. Findings go to artifacts/.
artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
fuzz_one() {
  local target="$1" secs="$2" dict="$3"
  shift 3
  local work="$build/fuzz-corpus-$target" log="$build/$target.log"
  mkdir -p "$work"
  local dict_flag=()
  if [ -n "$dict" ]; then dict_flag=(-dict="$dict"); fi
  echo "fuzz: fuzzing $target for ${secs}s (scratch corpus: $work)" >&2
  local start rc
  start=$(date +%s)
  set +e
  # -malloc_limit_mb catches one huge block; the targets themselves check
  # the total allocated against the input size. -max_len: the real files go
  # up to 330 KB, but small inputs reach the same code far faster.
  "$build/$target" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=16384 "${dict_flag[@]}" -artifact_prefix="$artifacts/$target-" -print_final_stats=1 \
    "$work" "$@" 2>"$log"
  rc=$?
  set -e
  # libFuzzer's log is long: show its statistics, and on a finding the
  # report without the progress lines.
  if [ "$rc" -ne 0 ]; then
    grep -avE '^(#[0-9]+ |	NEW_FUNC)' "$log" >&2 || true
    echo "fuzz: $target FAILED (exit $rc) after $(($(date +%s) - start))s; findings:" >&2
    # libFuzzer names each input it saves (crash-, timeout-, oom-, leak-...).
    grep -ao 'Test unit written to .*' "$log" | sed 's/^Test unit written to //' >&2
    echo "fuzz: reproduce with: $build/$target FILE" >&2
    exit 1
  fi
  grep -aE '^(#[0-9]+ +DONE|Done|stat::)' "$log" >&2 || true
}

aam_seeds=("$root/fuzz/corpus")
if [ -d "$shared/data/aam-real" ]; then aam_seeds+=("$shared/data/aam-real"); fi
share=$(((seconds - seconds / 2) / 4))
fuzz_one fuzz_reader $((seconds / 2)) "$root/fuzz/aam.dict" "${aam_seeds[@]}"
if [ "$share" -gt 0 ]; then
  fuzz_one fuzz_ply_off "$share" "" "$root/fuzz/corpus_mesh"
  fuzz_one fuzz_obj_stl "$share" "" "$root/fuzz/corpus_mesh"
  fuzz_one fuzz_pipeline "$share" "" "$root/fuzz/corpus_pipeline"
  fuzz_one fuzz_gltf "$share" "" "$root/fuzz/corpus_gltf"
fi
echo "fuzz: no findings in ${seconds}s" >&2
