// aamopt: read, check, convert and optimize XVR AAM meshes. This file holds only the
// subcommand table; each subcommand lives in cmd_<name>.cpp.
#include "command.h"
#include "exit_codes.h"
#include "heap_tuning.h"

#include <aam/aamio.h>
#include <aam/mesh_files.h>

#include <fmt/format.h>

#include <exception>
#include <string>
#include <vector>

namespace {

/// The subcommands, in the order `aamopt --help` lists them.
constexpr aam::cli::RegisterCommand kCommands[] = {
    aam::cli::register_info,    aam::cli::register_validate, aam::cli::register_convert,
    aam::cli::register_compare, aam::cli::register_optimize, aam::cli::register_run,
    aam::cli::register_bake,    aam::cli::register_render,   aam::cli::register_filters,
    aam::cli::register_help,
};

} // namespace

int main(int argc, char** argv) {
  using namespace aam::cli;
  tune_heap();
  aam::silence_openmesh();

  CLI::App app{"aamopt: read, check, convert, optimize and light XVR AAM meshes (text and binary).",
               "aamopt"};
  app.set_version_flag("--version",
                       fmt::format("aamopt {} (aamio {}.{}.{})", AAMOPT_VERSION, AAMIO_VERSION_MAJOR,
                                   AAMIO_VERSION_MINOR, AAMIO_VERSION_PATCH));
  app.require_subcommand(1);
  std::vector<Command> commands;
  for (RegisterCommand add : kCommands)
    commands.push_back(add(app));
  app.footer(std::string(kExitCodesHelp) +
             "\nMessages go to stderr as one line each, file first (FILE:LINE:COL: error: ...).\n"
             "Run 'aamopt COMMAND --help' for a command's options and examples.\n\n"
             "Examples:\n"
             "  aamopt info scene.aam\n"
             "  aamopt validate --strict assets/*.aam\n"
             "  aamopt convert scene.aam scene.obj\n"
             "  aamopt compare scene.aam scene_lod1.aam\n"
             "  aamopt optimize scene.aam -o scene-opt.aam\n"
             "  aamopt filters");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
      return app.exit(e); // --help, --version
    std::string where = "aamopt", names;
    for (const Command& c : commands) {
      if (c.app->parsed()) where += " " + c.app->get_name();
      names += (names.empty() ? "" : ", ") + c.app->get_name();
    }
    if (where == "aamopt" && argc > 1 && argv[1][0] != '-')
      fmt::print(stderr, "aamopt: error: unknown command '{}'; expected one of {} (see aamopt --help)\n",
                 argv[1], names);
    else
      fmt::print(stderr, "{}: error: {} (see {} --help)\n", where, e.what(), where);
    return kExitUsage;
  }

  for (const Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const std::exception& e) {
      // note: the library reports bad input as diagnostics, never by
      // throwing; what lands here is the system failing (memory, files).
      fmt::print(stderr, "aamopt {}: error: {}\n", c.app->get_name(), e.what());
      return kExitIoError;
    }
  }
  return kExitUsage; // unreachable: require_subcommand(1)
}
