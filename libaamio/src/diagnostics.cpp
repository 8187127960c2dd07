// Diagnostic text (see diagnostics.h).
#include <aam/diagnostics.h>

namespace aam {

std::string Diagnostic::format() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
  s += severity == Severity::Error ? ": error: " : severity == Severity::Warning ? ": warning: " : ": note: ";
  if (!expected.empty()) {
    s += "expected " + expected;
    if (!found.empty()) s += ", found " + found;
  } else {
    s += found;
  }
  if (!note.empty()) s += "; " + note;
  return s;
}

} // namespace aam
