# Test plugins for tests/filters/test_filter_host.cpp and tests/test_cli.cpp.
# Each group goes to its own directory under the build tree, never next to
# aamopt: the CLI would otherwise load the broken ones on every run.
#   test-plugins/good/   aamopt_filter_testgood.so: filters with known effects
#   test-plugins/mixed/  aamopt_filter_testmixed.so: a good table with bad entries
#   test-plugins/bad/    one library per way a plugin can be refused
function(aam_test_plugin name dir)
  add_library(aamopt_filter_${name} MODULE ${ARGN})
  set_target_properties(aamopt_filter_${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/test-plugins/${dir})
  target_link_libraries(aamopt_filter_${name} PRIVATE aamio_filter aam_warnings)
  target_link_options(aamopt_filter_${name} PRIVATE -Wl,--no-undefined)
endfunction()

aam_test_plugin(testgood good test_plugin_good.cpp)
aam_test_plugin(testmixed mixed test_plugin_mixed.cpp)
foreach(variant badabi badversion badflags badsize nosymbol nulltable)
  aam_test_plugin(${variant} bad test_plugin_bad.cpp)
  target_compile_definitions(aamopt_filter_${variant} PRIVATE AAM_TEST_VARIANT_${variant})
endforeach()

add_custom_target(aam_test_plugins DEPENDS aamopt_filter_testgood aamopt_filter_testmixed
  aamopt_filter_badabi aamopt_filter_badversion aamopt_filter_badflags aamopt_filter_badsize
  aamopt_filter_nosymbol aamopt_filter_nulltable)
set(AAM_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/test-plugins PARENT_SCOPE)
