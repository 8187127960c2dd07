// How aamopt talks to people and scripts: every message is one line, file
// first, in the compiler style editors and CI logs understand
// (`FILE:LINE:COL: error: ...`, or `FILE: error: ...` without a position).
#pragma once

#include <aam/diagnostics.h>

#include <cstdio>
#include <string_view>
#include <vector>

namespace aam::cli {

/// Prints `FILE: error: MESSAGE` on stderr.
void print_error(std::string_view file, std::string_view message);

/// Prints `FILE: note: MESSAGE` on stderr.
void print_note(std::string_view file, std::string_view message);

/// Prints each diagnostic as one Diagnostic::format() line on `out`.
void print_diagnostics(std::FILE* out, const std::vector<Diagnostic>& diagnostics);

/// The message part of a diagnostic (no file, position or severity):
/// "expected X, found Y; note".
std::string diagnostic_message(const Diagnostic& diagnostic);

/// "error", "warning" or "note".
const char* severity_name(Severity severity);

} // namespace aam::cli

namespace aam::cli {

/// Prints a failed Status as `FILE: error: ...` on stderr. Status messages
/// start with the file name (`FILE: what`); `file` is used when it does not.
void print_status_error(std::string_view file, const Status& status);

} // namespace aam::cli
