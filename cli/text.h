// Text helpers for what aamopt prints: counts with their noun, lists, and
// paragraphs wrapped for a terminal.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace aam::cli {

/// "1 vertex", "3 vertices".
std::string plural(size_t n, const char* one, const char* many);

/// "a, b, c".
std::string join(const std::vector<std::string>& parts);

/// `text` wrapped at `width` columns, each line prefixed by `indent`.
std::string wrap(const std::string& text, const std::string& indent, size_t width = 100);

} // namespace aam::cli
