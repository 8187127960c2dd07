// Text helpers for what aamopt prints: counts with their noun, lists, and
// paragraphs wrapped for a terminal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace aam::cli {

/// "1 vertex", "3 vertices".
std::string plural(size_t n, const char* one, const char* many);

/// "a, b, c".
std::string join(const std::vector<std::string>& parts);

/// `text` safe to print on a terminal: control characters (C0, DEL) and
/// bytes that are not valid UTF-8 become \xNN, so a name read from a file
/// can carry no escape sequence and the output stays valid UTF-8. Valid
/// UTF-8 (an accented name) is kept as it is.
std::string printable(std::string_view text);

/// `text` wrapped at `width` columns, each line prefixed by `indent`.
std::string wrap(const std::string& text, const std::string& indent, size_t width = 100);

} // namespace aam::cli
