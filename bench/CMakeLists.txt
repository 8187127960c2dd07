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
# The end-to-end row runs the aamopt process built beside it.
add_dependencies(bench_parse aamopt)

# bench_filters: weld + normals + split throughput, and reorder beside a
# direct meshoptimizer call on the same index buffer (see bench/README.md).
# (Imported targets are per directory: find meshoptimizer here too.)
find_package(meshoptimizer REQUIRED)
add_executable(bench_filters bench_filters.cpp)
target_link_libraries(bench_filters PRIVATE aam_filters aam_testsupport meshoptimizer::meshoptimizer aam_warnings)
target_include_directories(bench_filters PRIVATE ${PROJECT_SOURCE_DIR}/cli) # heap_tuning.h

# bench_simplify: the simplify filter and its core beside meshoptimizer, with
# the Python peers' outputs (bench/simplify_peers.sh) measured by aam_measure;
# broken UV seams on a generated mesh with two UV layers (see bench/README.md).
add_executable(bench_simplify bench_simplify.cpp uv_seams.cpp)
target_link_libraries(bench_simplify PRIVATE aam_filters aam_measure aamio_interop aam_testsupport
  meshoptimizer::meshoptimizer aam_warnings)
target_include_directories(bench_simplify PRIVATE ${PROJECT_SOURCE_DIR}/cli) # heap_tuning.h
