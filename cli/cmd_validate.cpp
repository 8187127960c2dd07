// `aamopt validate FILE... [--strict]`: check files, one diagnostic a line.
#include "command.h"
#include "exit_codes.h"
#include "input.h"
#include "messages.h"

#include <fmt/format.h>

#include <algorithm>
#include <memory>

namespace aam::cli {

namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  bool strict = false;
  bool quiet = false;
};

int run_validate(const ValidateOptions& options) {
  int code = kExitOk;
  size_t failed = 0, warnings = 0, notes = 0;
  for (const std::string& file : options.files) {
    LoadedAam in = load_input(file, InputOptions{options.strict, false});
    std::vector<Diagnostic> messages = in.diagnostics;
    if (in.document)
      for (const CheckedTexture& t : check_textures(*in.document, in.path))
        if (!t.exists) messages.push_back(missing_texture_note(in.path, t));
    for (const Diagnostic& d : messages) {
      warnings += d.severity == Severity::Warning;
      notes += d.severity == Severity::Note;
    }
    print_diagnostics(stdout, messages);
    if (in.exit_code != kExitOk) ++failed;
    // An unreadable file (3) outranks an invalid one (1).
    code = std::max(code, in.exit_code);
  }
  std::fflush(stdout);
  if (!options.quiet)
    fmt::print(stderr, "validate: {} file{}, {} with errors, {} warning{}, {} note{}\n", options.files.size(),
               options.files.size() == 1 ? "" : "s", failed, warnings, warnings == 1 ? "" : "s", notes,
               notes == 1 ? "" : "s");
  return code;
}

} // namespace

Command register_validate(CLI::App& parent) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* app = parent.add_subcommand("validate", "Check AAM files; print one line per problem found.");
  app->add_option("FILE", options->files, "AAM files (text or binary, any extension)")->required();
  app->add_flag("--strict", options->strict,
                "Treat warnings (stray braces, unknown tags, wrapped group ids, ...) as errors");
  app->add_flag("-q,--quiet", options->quiet, "Omit the summary line on stderr");
  app->footer("Reads every FILE and prints each diagnostic on stdout as one line:\n"
              "  FILE:LINE:COL: error|warning|note: expected X, found Y[; note]\n"
              "The reader stops at a file's first error, so a file has at most one error line.\n"
              "Notes (a texture file missing next to FILE) never fail a file, even with --strict.\n"
              "A summary line goes to stderr, so stdout holds only diagnostics.\n"
              "Exit 0 when no file has an error, 1 when one has, 3 when a file cannot be read\n"
              "(3 wins over 1).\n\n"
              "Example:\n"
              "  aamopt validate --strict assets/*.aam");
  return {app, [options] { return run_validate(*options); }};
}

} // namespace aam::cli
