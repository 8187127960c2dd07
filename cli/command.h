// The subcommand contract of aamopt: each cli/cmd_<name>.cpp defines one
// register_<name> function that adds its CLI::App (options bound to a struct
// it owns, help text, an example) and returns how to run it. main.cpp holds
// only the table of these functions.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace aam::cli {

/// A registered subcommand: its parser and the action run when it was chosen
/// on the command line. `run` returns an ExitCode (exit_codes.h).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// A CLI11 check that a number is finite (CLI::Range lets NaN through:
/// every comparison with NaN is false).
CLI::Validator finite_number();

/// Signature of every register function: adds the subcommand to `parent`.
using RegisterCommand = Command (*)(CLI::App& parent);

Command register_info(CLI::App& parent);     ///< cmd_info.cpp
Command register_validate(CLI::App& parent); ///< cmd_validate.cpp
Command register_convert(CLI::App& parent);  ///< cmd_convert.cpp
Command register_compare(CLI::App& parent);  ///< cmd_compare.cpp
Command register_filters(CLI::App& parent);  ///< cmd_filters.cpp
Command register_help(CLI::App& parent);     ///< cmd_help.cpp
Command register_optimize(CLI::App& parent); ///< cmd_optimize.cpp
Command register_run(CLI::App& parent);      ///< cmd_run.cpp
Command register_render(CLI::App& parent);   ///< cmd_render.cpp
Command register_bake(CLI::App& parent);     ///< cmd_bake.cpp

} // namespace aam::cli
