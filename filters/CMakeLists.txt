# The core filters (the layer above the host). Three targets:
#   aam_filters          the algorithms as plain functions (weld(), normals(),
#                        ...), one file per filter with its binding table
#                        (filter_binding.h); linked by the core plugin, the
#                        tests and the benchmarks, never by the CLI
#   aamopt_filter_core   the plugin that hands the core filters to the host;
#                        aamopt loads it at run time like any third-party plugin
#   aam_filter_names     the core filters' ids and the parameter names the CLI
#                        sets (names/aam/core_filter_names.h): names, no code
find_package(meshoptimizer REQUIRED)
find_package(TBB REQUIRED) # before CGAL, whose Find modules include an old FindTBB
# The baker's lightmap atlas (bake/atlas.cpp) flattens charts with CGAL's
# Surface_mesh_parameterization (header-only, Eigen for its solvers; only
# bake/chart_param.cpp includes it) and packs them with stb_rect_pack (the
# implementation is in Debian's libstb.so). OpenMesh was found at the top
# level before this, so CGAL's Find modules cannot break it; like every
# find_package here, what CGAL sets stays in this directory's scope.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.1.0 REQUIRED) # CGAL's solvers; EIGEN3_FOUND is what the next line looks at
include(CGAL_Eigen3_support)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# The one CGAL translation unit, on its own so that CGAL's compile flags
# (-frounding-math) stay off the other filters; its objects go into
# aam_filters, its link dependencies (GMP, MPFR) with them.
add_library(aam_bake_param OBJECT bake/chart_param.cpp)
target_link_libraries(aam_bake_param PRIVATE CGAL::CGAL CGAL::Eigen3_support aam_warnings)
set_target_properties(aam_bake_param PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(aam_filter_names INTERFACE)
target_include_directories(aam_filter_names INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/names)

# One filter per line of core_filters.def, each compiled from <id>.cpp: the
# list is the one place a core filter is registered.
file(STRINGS core_filters.def core_filter_lines REGEX "^AAM_CORE_FILTER\\(")
set(core_filter_sources "")
foreach(line ${core_filter_lines})
  string(REGEX REPLACE "^AAM_CORE_FILTER\\(([a-z0-9_]+)\\).*" "\\1.cpp" source "${line}")
  list(APPEND core_filter_sources ${source})
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS core_filters.def)

# The baker's other parts (bake.cpp is the filter): lights, scene, UV layer,
# texels, integrator (Embree through aam_raytrace, TBB over rows), denoiser,
# seams, pages (aam_image).
set(bake_sources
  bake/lights.cpp
  bake/geometry.cpp
  bake/texture_color.cpp
  bake/uv_layer.cpp
  bake/texels.cpp
  bake/integrator.cpp
  bake/fill.cpp
  bake/denoise.cpp
  bake/seams.cpp
  bake/lightmap.cpp
  bake/apply.cpp
)

add_library(aam_filters STATIC
  ${core_filter_sources}
  common/remap.cpp
  common/merge.cpp
  simplify/simplify_core.cpp
  bake/atlas.cpp
  ${bake_sources}
)
target_include_directories(aam_filters PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_filters PUBLIC aamio aamio_filter aam_filter_names
  PRIVATE meshoptimizer::meshoptimizer aam_warnings aam_bake_param PkgConfig::STB aam_raytrace aam_image TBB::tbb)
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
  target_link_libraries(aamopt_filter_${name} PRIVATE aam_filters aamio aamio_filter aam_warnings)
  # A symbol missing at link time would otherwise surface only as dlopen's
  # "undefined symbol" when aamopt starts.
  target_link_options(aamopt_filter_${name} PRIVATE -Wl,--no-undefined)
  install(TARGETS aamopt_filter_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/aamopt)
endfunction()
aam_add_plugin(core core_plugin.cpp)
