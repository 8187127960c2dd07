# GoogleTest suites, one file per source file or feature covered; run by ctest.
include(GoogleTest)

# The project's shared corpus (real exporter files, raw meshes) lives outside
# the repository; tests that need it skip with a message when it is absent.
set(AAM_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Directory holding data/aam-real and data/raw (tests skip without it)")

add_subdirectory(support)
add_subdirectory(plugins) # test plugins for the host and CLI tests

# aam_test(NAME SOURCES file... LIBS lib...)
function(aam_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} aam_testsupport GTest::gtest GTest::gtest_main aam_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${name}")
endfunction()

aam_test(test_float_text SOURCES test_float_text.cpp LIBS aamio)
# float_text.h is internal to libaamio; its test reaches into the sources.
target_include_directories(test_float_text PRIVATE ${PROJECT_SOURCE_DIR}/libaamio/src)
aam_test(test_reader_errors SOURCES test_reader_errors.cpp LIBS aamio)
aam_test(test_roundtrip_generated SOURCES test_roundtrip_generated.cpp LIBS aamio)
aam_test(test_spec_examples SOURCES test_spec_examples.cpp LIBS aamio)
aam_test(test_real_files SOURCES test_real_files.cpp LIBS aamio)
aam_test(test_data_files SOURCES test_data_files.cpp LIBS aamio)
aam_test(test_queries SOURCES test_queries.cpp LIBS aamio)
aam_test(test_file_io SOURCES test_file_io.cpp LIBS aamio)
aam_test(test_raytrace SOURCES test_raytrace.cpp LIBS aam_raytrace)
aam_test(test_openmesh_bridge SOURCES test_openmesh_bridge.cpp LIBS aamio_interop)
aam_test(test_openmesh_module SOURCES test_openmesh_module.cpp LIBS aamio_interop)
# The PLY and OFF readers are internal to interop; their test reaches into
# its sources (and replaces operator new to catch allocations a count asks for).
aam_test(test_ply_off_readers SOURCES interop/test_ply_off_readers.cpp LIBS aamio_interop)
target_include_directories(test_ply_off_readers PRIVATE ${PROJECT_SOURCE_DIR}/libaamio/interop/src)
aam_test(test_gltf_reader SOURCES test_gltf_reader.cpp LIBS aamio_interop aam_filters draco meshoptimizer nlohmann_json::nlohmann_json)
aam_test(test_cli SOURCES test_cli.cpp LIBS aamio aam_clitest nlohmann_json::nlohmann_json)
aam_test(test_cli_files SOURCES test_cli_files.cpp LIBS aam_clitest)
aam_test(test_cli_hardening SOURCES test_cli_hardening.cpp LIBS aam_clitest nlohmann_json::nlohmann_json)
# The CLI tests run the real binary.
add_dependencies(test_cli aamopt)
add_dependencies(test_cli_files aamopt aam_test_plugins)
add_dependencies(test_cli_hardening aamopt)

# Filters: the algorithms are called directly (aam_filters); the host and
# the plugin loading are tested through aam_host.
foreach(t weld compact cleanup normals split reorder filter_invariants simplify)
  aam_test(test_${t} SOURCES filters/test_${t}.cpp LIBS aam_filters)
endforeach()
# The baker's lightmap atlas (filters/bake/atlas.h, internal to aam_filters).
aam_test(test_atlas SOURCES filters/test_atlas.cpp LIBS aam_filters)
aam_test(test_filter_host SOURCES filters/test_filter_host.cpp LIBS aam_host aam_filters aam_cli)
aam_test(test_filter_binding SOURCES filters/test_filter_binding.cpp LIBS aam_host aam_filters)
add_dependencies(test_filter_host aam_test_plugins aamopt_filter_core)
target_compile_definitions(test_filter_host PRIVATE AAM_TEST_PLUGIN_DIR="${AAM_TEST_PLUGIN_DIR}")
# The CLI tests load the test plugins too (AAMOPT_PLUGIN_PATH) and need the
# core plugin next to aamopt.
add_dependencies(test_cli aam_test_plugins)
target_compile_definitions(test_cli PRIVATE AAM_TEST_PLUGIN_DIR="${AAM_TEST_PLUGIN_DIR}")

# The example plugin, built out of tree against an installed aamio and run by
# the installed aamopt (see example_plugin_test.cmake).
add_test(NAME example_plugin COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/example_plugin_test.cmake)
set_tests_properties(example_plugin PROPERTIES LABELS example_plugin TIMEOUT 300)

# Surface distances and UV stretch (measure/, CGAL inside).
aam_test(test_measure SOURCES test_measure.cpp LIBS aam_measure)

# The include rules of docs/architecture.md, on every source file.
add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.cmake)
set_tests_properties(layers PROPERTIES LABELS layers)

# docs/filters.md is `aamopt filters --markdown`: generated from the filters'
# binding tables, so the documentation cannot drift from the code.
add_test(NAME filters_doc COMMAND ${CMAKE_COMMAND} -DAAMOPT=$<TARGET_FILE:aamopt>
  -DDOC=${PROJECT_SOURCE_DIR}/docs/filters.md -P ${CMAKE_CURRENT_SOURCE_DIR}/filters_doc_test.cmake)
set_tests_properties(filters_doc PROPERTIES LABELS filters_doc)
# The OBJ and STL readers, likewise internal to interop (and OpenMesh's
# readers, which they replace, for the documents files gave before).
aam_test(test_obj_stl_readers SOURCES interop/test_obj_stl_readers.cpp LIBS aamio_interop)
aam_test(test_gltf_writer SOURCES test_gltf_writer.cpp LIBS aamio_interop aam_clitest nlohmann_json::nlohmann_json draco::draco meshoptimizer::meshoptimizer)
target_include_directories(test_obj_stl_readers PRIVATE ${PROJECT_SOURCE_DIR}/libaamio/interop/src)

# Pictures (image/) and the renderer (render/, and `aamopt render`).
# test_image makes a JPG with stb_image_write (in Debian's libstb.so).
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
aam_test(test_image SOURCES test_image.cpp LIBS aam_image PkgConfig::STB)
# (Imported targets are per directory: find TBB here too, for global_control.)
find_package(TBB REQUIRED)
aam_test(test_render SOURCES test_render.cpp LIBS aam_render aam_image aam_filters aam_clitest TBB::tbb)
aam_test(test_cli_render SOURCES test_cli_render.cpp LIBS aam_clitest aam_image aamio)
add_dependencies(test_cli_render aamopt)

# The lightmap baker (filters/bake.h and its parts in filters/bake/).
aam_test(test_bake SOURCES filters/test_bake.cpp LIBS aam_filters aam_image TBB::tbb)
aam_test(test_cli_bake SOURCES test_cli_bake.cpp LIBS aamio aam_image aam_clitest nlohmann_json::nlohmann_json)
add_dependencies(test_cli_bake aamopt aamopt_filter_core)

# --- The web suite (tests/web, issue 11): aamopt's glTF output as a user sees
# it. For each AAM file, `aamopt convert` to .glb plain, --draco and
# --meshopt; the Khronos validator (0 errors, 0 warnings); three.js in
# headless Chromium (the triangles per object of `aamopt info --json`, a frame
# that is not blank). Node.js, Chromium and tests/web/node_modules come from
# scripts/setup.sh; when one is missing these tests fail, never skip.
# web_selftest checks the tools themselves on files of known content.
# Outputs and screenshots stay in the build tree (tests/web-out/) to look at.
find_program(AAM_NODE NAMES node nodejs)
if(NOT AAM_NODE)
  set(AAM_NODE node) # not found: the tests fail, saying so
endif()
set(AAM_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
add_test(NAME web_selftest COMMAND ${AAM_NODE} ${AAM_WEB_DIR}/selftest.mjs)
# The bundled files: data/spec (boxes.aam, frames, a character's tracks,
# sub-materials) and spot.aam, so that something runs without the corpus.
add_test(NAME web_bundled COMMAND ${AAM_NODE} ${AAM_WEB_DIR}/run_checks.mjs
  --aamopt $<TARGET_FILE:aamopt> --out ${CMAKE_CURRENT_BINARY_DIR}/web-out/bundled
  ${PROJECT_SOURCE_DIR}/data/spec ${PROJECT_SOURCE_DIR}/data/samples/spot.aam)
# Every file of the shared corpus (skips, exit 77, when it is absent).
add_test(NAME web_real COMMAND ${AAM_NODE} ${AAM_WEB_DIR}/run_checks.mjs
  --aamopt $<TARGET_FILE:aamopt> --out ${CMAKE_CURRENT_BINARY_DIR}/web-out/real
  --shared ${AAM_SHARED_DIR})
set_tests_properties(web_selftest web_bundled web_real PROPERTIES LABELS web TIMEOUT 300)
set_tests_properties(web_real PROPERTIES SKIP_RETURN_CODE 77)
# --- end of the web suite
