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
  common/merge.cpp
  cleanup.cpp
  weld.cpp
  compact.cpp
  normals.cpp
  split.cpp
  reorder.cpp
  simplify.cpp
  simplify/simplify_core.cpp
)
target_include_directories(aam_filters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_filters PUBLIC aamio PRIVATE meshoptimizer::meshoptimizer aam_warnings)
# Hidden: linked into a plugin, the algorithms must not become exports of
# the .so (only AAM_DECLARE_PLUGIN's entry point is), or a host or another
# plugin defining the same names could interpose on them.
set_target_properties(aam_filters PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# Plugins are MODULE libraries named aamopt_filter_<name>.so, built next to
# aamopt (the host looks there, in ../lib/aamopt and in $AAMOPT_PLUGIN_PATH).
function(aam_add_plugin name)
  add_library(aamopt_filter_${name} MODULE ${ARGN})
  set_target_properties(aamopt_filter_${name} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(aamopt_filter_${name} PRIVATE aam_filters aamio aam_warnings)
  # A symbol missing at link time would otherwise surface only as dlopen's
  # "undefined symbol" when aamopt starts.
  target_link_options(aamopt_filter_${name} PRIVATE -Wl,--no-undefined)
  install(TARGETS aamopt_filter_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/aamopt)
endfunction()
aam_add_plugin(core core_plugin.cpp)

add_library(aam_filter_host STATIC
  host/filter_registry.cpp
  host/plugin_loader.cpp
  host/pipeline.cpp
  host/run.cpp
  host/progress_bar.cpp
  host/filter_json.cpp
)
# Sources include "host/pipeline.h", ...: names like run.h stay unambiguous.
target_include_directories(aam_filter_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_filter_host PUBLIC aamio nlohmann_json::nlohmann_json PRIVATE ${CMAKE_DL_LIBS} aam_warnings)
# The installed plugin directory relative to the installed aamopt
# (bin/ -> lib/aamopt/), so an installed aamopt finds the core plugin
# whatever the prefix and libdir.
include(GNUInstallDirs)
file(RELATIVE_PATH aam_plugin_subdir "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}/aamopt")
target_compile_definitions(aam_filter_host PRIVATE AAMOPT_PLUGIN_INSTALL_SUBDIR="${aam_plugin_subdir}")
