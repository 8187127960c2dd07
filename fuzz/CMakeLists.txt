# The libFuzzer targets (AAM_FUZZ=ON, clang only), one per reader, and
# ctests that replay their corpora under ASan+UBSan. scripts/fuzz.sh drives
# them:
#   fuzz_reader     the AAM reader (text and binary)      corpus/
#   fuzz_ply_off    the PLY and OFF readers (interop)     corpus_mesh/
#   fuzz_obj_stl    the OBJ (and MTL) and STL readers     corpus_mesh/
#   fuzz_pipeline   pipeline files and ID:key=value steps corpus_pipeline/
#   fuzz_gltf       the glTF reader (GLB, .gltf, Draco, meshopt) corpus_gltf/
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
foreach(lib aamio aamio_interop aamio_filter aam_host aam_filters)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${AAM_FUZZ_SANITIZE})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
endforeach()

function(aam_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${AAM_FUZZ_SANITIZE})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARGN} aam_warnings)
endfunction()
aam_fuzz_target(fuzz_reader aamio)
aam_fuzz_target(fuzz_ply_off aamio_interop)
aam_fuzz_target(fuzz_obj_stl aamio_interop)
aam_fuzz_target(fuzz_pipeline aam_host aam_filters)
aam_fuzz_target(fuzz_gltf aamio_interop)
# The mesh readers are internal to interop: their targets reach into its sources.
target_include_directories(fuzz_ply_off PRIVATE ${PROJECT_SOURCE_DIR}/libaamio/interop/src)
target_include_directories(fuzz_obj_stl PRIVATE ${PROJECT_SOURCE_DIR}/libaamio/interop/src)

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

foreach(pair "fuzz_ply_off|corpus_mesh" "fuzz_obj_stl|corpus_mesh" "fuzz_pipeline|corpus_pipeline"
             "fuzz_gltf|corpus_gltf")
  string(REPLACE "|" ";" parts "${pair}")
  list(GET parts 0 target)
  list(GET parts 1 corpus)
  add_test(NAME ${target}_replay
    COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${target}> "-DDIRS=${CMAKE_CURRENT_SOURCE_DIR}/${corpus}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/replay.cmake)
  set_tests_properties(${target}_replay PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
