# Benchmarks. bench_parse: AAM text and binary parse throughput, next to
# OpenMesh's OBJ reader on the same generated mesh (see bench/README.md).
#
# The generated mesh comes from the test support library; it lives under
# tests/, so add it here when the tests are not built.
if(NOT TARGET aam_testsupport)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_BINARY_DIR}/tests/support)
endif()

add_executable(bench_parse bench_parse.cpp)
target_link_libraries(bench_parse PRIVATE aamio aam_testsupport OpenMeshCore aam_warnings)
