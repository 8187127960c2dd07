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

# bench_bake: the baker's rays/s beside raw Embree on the same rays, one
# thread against two, and (--scale) the 1M-triangle, 4096^2 run of aamopt
# bake with its peak memory (see bench/README.md); the Cycles peer is
# bench/bake_peers.sh.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
add_executable(bench_bake bench_bake.cpp)
target_link_libraries(bench_bake PRIVATE aam_filters aam_raytrace aam_image aam_testsupport embree TBB::tbb aam_warnings)
add_dependencies(bench_bake aamopt aamopt_filter_core)

# bench_render: `aamopt render`'s drawing speed at 1024^2 on a 100k-triangle
# scene, one and two threads (see bench/README.md).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE aam_render aam_image aam_filters aam_testsupport TBB::tbb aam_warnings)

# bench_atlas: the lightmap charter and packer on the real files (a sweep of
# chart angle, method and stretch limit) and on generated height fields.
add_executable(bench_atlas bench_atlas.cpp)
target_link_libraries(bench_atlas PRIVATE aam_filters aam_testsupport aam_warnings)
