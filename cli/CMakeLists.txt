# aamopt: the command line, a thin layer over libaamio. main.cpp holds the
# subcommand table; one cmd_<name>.cpp per subcommand; the rest is shared.
add_executable(aamopt
  main.cpp
  cmd_info.cpp
  cmd_validate.cpp
  cmd_convert.cpp
  cmd_compare.cpp
  cmd_optimize.cpp
  cmd_run.cpp
  cmd_filters.cpp
  cmd_help.cpp
  filter_text.cpp
  plugins.cpp
  session.cpp
  formats.cpp
  input.cpp
  lod_chain.cpp
  messages.cpp
  measure_json.cpp
  mesh_io.cpp
  output.cpp
  summary.cpp
)
# aam_filters (static): only for `convert`'s OBJ/PLY normals, which call the
# normals and split functions directly (the linker takes just those objects);
# filters are still run only through plugins.
target_link_libraries(aamopt PRIVATE aamio aamio_openmesh aam_filter_host aam_filters aam_measure CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json aam_warnings)
target_compile_definitions(aamopt PRIVATE AAMOPT_VERSION="${PROJECT_VERSION}")
# Built into the build root (CMAKE_RUNTIME_OUTPUT_DIRECTORY), next to the
# filter plugins it loads.
include(GNUInstallDirs)
install(TARGETS aamopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# aamopt runs no filter it links: it loads them, the core ones too, from
# aamopt_filter_core.so beside it. Building aamopt builds that plugin.
add_dependencies(aamopt aamopt_filter_core)
