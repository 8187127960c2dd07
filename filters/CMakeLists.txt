# Filters. Three layers, as in glTF-Transform (functions) and MeshLab (plugins):
#   aam_filters          the algorithms as plain functions (weld(), normals(), ...),
#                        one file per filter with its descriptor and registration;
#                        linked by the plugins, the tests and the benchmarks
#   aamopt_filter_core   the plugin that hands the core filters to the host;
#                        aamopt loads it at run time like any third-party plugin
#   aam_filter_host      finding and loading plugins, pipelines, progress; used by the CLI
find_package(meshoptimizer REQUIRED)

add_library(aam_filters STATIC
  common/remap.cpp
  cleanup.cpp
  weld.cpp
  compact.cpp
  normals.cpp
  split.cpp
  reorder.cpp
)
target_include_directories(aam_filters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_filters PUBLIC aamio PRIVATE meshoptimizer::meshoptimizer aam_warnings)

# Plugins are MODULE libraries named aamopt_filter_<name>.so, built next to
# aamopt (the host looks there, in ../lib/aamopt and in $AAMOPT_PLUGIN_PATH).
function(aam_add_plugin name)
  add_library(aamopt_filter_${name} MODULE ${ARGN})
  set_target_properties(aamopt_filter_${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(aamopt_filter_${name} PRIVATE aam_filters aamio aam_warnings)
  install(TARGETS aamopt_filter_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/aamopt)
endfunction()
aam_add_plugin(core core_plugin.cpp)

add_library(aam_filter_host STATIC
  host/plugin_loader.cpp
  host/pipeline.cpp
  host/progress_bar.cpp
)
target_include_directories(aam_filter_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/host)
target_link_libraries(aam_filter_host PUBLIC aamio PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} aam_warnings)
