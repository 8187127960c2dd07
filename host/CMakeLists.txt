# The filter host: the layer between libaamio and the filters.
#   aamio_filter (aamio::filter, shared)  the filter contract every plugin
#       links: aam/filter.h (Filter, FilterInfo, ParamSet, the plugin ABI)
#       and aam/filter_binding.h (a filter declared once: parameter and
#       output tables). Shared, so aamopt and its plugins run one copy.
#   aam_host (static)  what runs filters: the registry, plugin loading,
#       steps and pipeline files, running steps, plans (LOD chains) and the
#       JSON of filters, runs and reports (aam/host/*.h).
# Nothing here knows any particular filter.
add_library(aamio_filter src/filter.cpp)
add_library(aamio::filter ALIAS aamio_filter)
target_include_directories(aamio_filter PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(aamio_filter PUBLIC aamio PRIVATE aam_warnings)
set_target_properties(aamio_filter PROPERTIES EXPORT_NAME filter OUTPUT_NAME aamfilter)
install(TARGETS aamio_filter EXPORT aamioTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/aam/filter.h include/aam/filter_binding.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aam)

add_library(aam_host STATIC
  src/filter_registry.cpp
  src/plugin_loader.cpp
  src/pipeline.cpp
  src/run.cpp
  src/plan.cpp
  src/filter_json.cpp
  src/json_values.cpp
  src/report.cpp
)
target_link_libraries(aam_host PUBLIC aamio aamio_filter nlohmann_json::nlohmann_json
  PRIVATE ${CMAKE_DL_LIBS} aam_warnings)
# The installed plugin directory relative to the installed aamopt
# (bin/ -> lib/aamopt/), so an installed aamopt finds the core plugin
# whatever the prefix and libdir.
file(RELATIVE_PATH aam_plugin_subdir "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}/aamopt")
target_compile_definitions(aam_host PRIVATE AAMOPT_PLUGIN_INSTALL_SUBDIR="${aam_plugin_subdir}")
