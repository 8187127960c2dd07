# The libFuzzer target for the reader (AAM_FUZZ=ON, clang only) and a ctest
# that replays its corpus under ASan+UBSan. scripts/fuzz.sh drives both.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AAM_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# -O1 and -UNDEBUG come after the build type's flags, so whatever the build
# type, the library is optimized a little (fast enough to fuzz, stacks still
# readable) and keeps its asserts (write_string asserts check_document).
set(AAM_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g -O1 -UNDEBUG)

# The code under test: coverage instrumentation plus the sanitizers. Done on
# the target (not CMAKE_CXX_FLAGS) so it holds however the dir is configured;
# whatever else links aamio here (tests, the CLI, when a build dir has both
# AAM_FUZZ and AAM_BUILD_TESTS on) gets the sanitizer runtimes it now needs.
target_compile_options(aamio PRIVATE -fsanitize=fuzzer-no-link ${AAM_FUZZ_SANITIZE})
target_link_options(aamio INTERFACE -fsanitize=address,undefined)

add_executable(fuzz_reader fuzz_reader.cpp)
target_compile_options(fuzz_reader PRIVATE -fsanitize=fuzzer ${AAM_FUZZ_SANITIZE})
target_link_options(fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_reader PRIVATE aamio aam_warnings)

# Same cache entry as tests/ (which may be off in a fuzz-only build dir).
set(AAM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Directory holding data/aam-real and data/raw (tests skip without it)")

# Replays every corpus file once (and the real exporter files when present),
# failing on any sanitizer report, crash, timeout or broken promise.
enable_testing()
add_test(NAME fuzz_replay_corpus
  COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:fuzz_reader>
          "-DDIRS=${CMAKE_CURRENT_SOURCE_DIR}/corpus;${AAM_SHARED_DIR}/data/aam-real"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/replay.cmake)
set_tests_properties(fuzz_replay_corpus PROPERTIES LABELS fuzz TIMEOUT 600)
