// One-line messages (see messages.h).
#include "messages.h"

#include <fmt/format.h>

namespace aam::cli {

void print_error(std::string_view file, std::string_view message) {
  fmt::print(stderr, "{}: error: {}\n", file, message);
}

void print_note(std::string_view file, std::string_view message) {
  fmt::print(stderr, "{}: note: {}\n", file, message);
}

void print_diagnostics(std::FILE* out, const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics)
    fmt::print(out, "{}\n", d.format());
}

std::string diagnostic_message(const Diagnostic& d) {
  Diagnostic bare = d;
  bare.file.clear();
  bare.line = 0;
  // format() gives ": <severity>: <message>" for an empty file and no line.
  std::string s = bare.format();
  std::string prefix = std::string(": ") + severity_name(d.severity) + ": ";
  return s.compare(0, prefix.size(), prefix) == 0 ? s.substr(prefix.size()) : s;
}

const char* severity_name(Severity severity) {
  switch (severity) {
  case Severity::Error: return "error";
  case Severity::Warning: return "warning";
  case Severity::Note: return "note";
  }
  return "error";
}

} // namespace aam::cli

namespace aam::cli {

void print_status_error(std::string_view file, const Status& status) {
  std::string_view m = status.message;
  if (m.size() > file.size() + 2 && m.substr(0, file.size()) == file && m.substr(file.size(), 2) == ": ")
    m.remove_prefix(file.size() + 2);
  print_error(file, m);
}

} // namespace aam::cli
