# aamopt: the command line, a thin layer over libaamio. main.cpp holds the
# subcommand table; one cmd_<name>.cpp per subcommand; the rest is shared.
add_executable(aamopt
  main.cpp
  cmd_info.cpp
  cmd_validate.cpp
  cmd_convert.cpp
  formats.cpp
  input.cpp
  messages.cpp
  mesh_io.cpp
  output.cpp
  summary.cpp
)
target_link_libraries(aamopt PRIVATE aamio aamio_openmesh CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  aam_warnings)
target_compile_definitions(aamopt PRIVATE AAMOPT_VERSION="${PROJECT_VERSION}")
# Built into the build root (CMAKE_RUNTIME_OUTPUT_DIRECTORY), next to the
# filter plugins it loads.
include(GNUInstallDirs)
install(TARGETS aamopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
