#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS]
#
# Builds the reader's libFuzzer target with clang, ASan and UBSan in
# build-fuzz/, replays the committed corpus (ctest -L fuzz), then fuzzes for
# SECONDS (default 60) with one worker. Exits non-zero and prints the input
# path on any finding (crash, sanitizer report, timeout, out-of-memory, or a
# broken writer/reader promise, see fuzz/fuzz_reader.cpp).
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
cmake --build "$build" --parallel "$jobs" --target fuzz_reader

echo "fuzz: replaying the corpus under ASan+UBSan" >&2
# note: the test lives in the fuzz/ subdirectory, which calls enable_testing()
# itself (the top level only does with AAM_BUILD_TESTS=ON).
ctest --test-dir "$build/fuzz" -L fuzz --output-on-failure

if [ "$seconds" -eq 0 ]; then exit 0; fi

# New inputs go to the scratch corpus (the first directory); the committed
# seeds and the real files are read-only seeds. Findings go to artifacts/.
work="$build/fuzz-corpus"
artifacts="$build/fuzz-artifacts"
mkdir -p "$work" "$artifacts"
seeds=("$root/fuzz/corpus")
if [ -d "$shared/data/aam-real" ]; then seeds+=("$shared/data/aam-real"); fi

echo "fuzz: fuzzing the reader for ${seconds}s (scratch corpus: $work)" >&2
start=$(date +%s)
set +e
# -malloc_limit_mb catches one huge block; the target itself checks the total
# the reader allocates against the input size. -max_len: the real files go up
# to 330 KB, but small inputs reach the same code far faster.
"$build/fuzz_reader" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
  -max_len=16384 -dict="$root/fuzz/aam.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$work" "${seeds[@]}" 2>"$build/fuzz.log"
rc=$?
set -e

# libFuzzer's log is long: show its statistics, and on a finding the report
# without the progress lines.
if [ "$rc" -ne 0 ]; then
  grep -avE '^(#[0-9]+ |	NEW_FUNC)' "$build/fuzz.log" >&2 || true
  echo "fuzz: FAILED (exit $rc) after $(($(date +%s) - start))s; findings:" >&2
  # libFuzzer names each input it saves (crash-, timeout-, oom-, leak-...).
  grep -ao 'Test unit written to .*' "$build/fuzz.log" | sed 's/^Test unit written to //' >&2
  echo "fuzz: reproduce with: $build/fuzz_reader FILE" >&2
  exit 1
fi
grep -aE '^(#[0-9]+ +DONE|Done|stat::)' "$build/fuzz.log" >&2 || true
echo "fuzz: no findings in ${seconds}s" >&2
