// aamopt's exit codes: one meaning each, the same for every subcommand, so
// scripts running aamopt over folders of assets can tell bad assets from a
// bad command line and from a full disk.
#pragma once

namespace aam::cli {

enum ExitCode : int {
  kExitOk = 0,           ///< success (warnings and notes allowed)
  kExitInvalidInput = 1, ///< an input file is not valid (an error, or a warning with --strict)
  kExitUsage = 2,        ///< bad command line: unknown option, missing argument, IN = OUT, ...
  kExitIoError = 3,      ///< a file could not be read, or an output could not be written
  /// Interrupted (SIGINT, Ctrl-C) while filters ran: nothing was written.
  /// 128 + SIGINT, what a shell reports for a process killed by Ctrl-C, so
  /// scripts that already test for that need no new case.
  kExitCancelled = 130,
};

/// The text of `aamopt --help` and docs/cli.md that explains the codes.
inline constexpr const char* kExitCodesHelp =
    "Exit codes:\n"
    "  0  success (warnings and notes allowed)\n"
    "  1  invalid input: an input file has an error (with --strict, a warning), or a filter failed on it\n"
    "  2  usage error: unknown option, missing or conflicting arguments\n"
    "  3  I/O failure: an input cannot be read, an output cannot be written\n"
    "  130  cancelled (Ctrl-C while filters ran): nothing was written\n";

} // namespace aam::cli
