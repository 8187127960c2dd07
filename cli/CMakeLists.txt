# aamopt: the command line, a client of the host (filters run through it,
# loaded from plugins), libaamio and its interop, and measure/. main.cpp holds
# the subcommand table; one cmd_<name>.cpp per subcommand; the rest, the
# support the commands share, is the aam_cli library (the tests link it too).
#
# Layering is a build fact here: no target below links aam_filters or has the
# filters' include directory; aam_filter_names gives the core filters' ids
# and the parameter names the commands set, nothing else (see
# docs/architecture.md; tests/test_layers checks the includes too).
add_library(aam_cli STATIC
  command.cpp
  session.cpp
  progress_bar.cpp
  filter_text.cpp
  plugins.cpp
  input.cpp
  info_json.cpp
  measure_json.cpp
  messages.cpp
  output.cpp
  text.cpp
)
target_include_directories(aam_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aam_cli PUBLIC aamio aamio_interop aam_host aam_measure aam_filter_names CLI11::CLI11
  fmt::fmt nlohmann_json::nlohmann_json PRIVATE aam_warnings)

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
  cmd_render.cpp
  cmd_bake.cpp
)
target_link_libraries(aamopt PRIVATE aam_cli aam_warnings)
target_link_libraries(aamopt PRIVATE aam_render aam_image)
target_compile_definitions(aamopt PRIVATE AAMOPT_VERSION="${PROJECT_VERSION}")
# Built into the build root (CMAKE_RUNTIME_OUTPUT_DIRECTORY), next to the
# filter plugins it loads.
include(GNUInstallDirs)
install(TARGETS aamopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# aamopt runs no filter it links: it loads them, the core ones too, from
# aamopt_filter_core.so beside it. Building aamopt builds that plugin.
add_dependencies(aamopt aamopt_filter_core)
