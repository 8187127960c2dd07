// Positions and descriptions for diagnostics (see cursor.h).
#include "cursor.h"

#include <algorithm>

namespace aam::detail {

Location locate(std::string_view bytes, size_t offset, bool lf_only) {
  offset = std::min(offset, bytes.size());
  Location loc;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    char c = bytes[i];
    if (c == '\n') {
      ++loc.line;
      line_start = i + 1;
    } else if (c == '\r' && !lf_only) {
      // CR LF counts once: the LF that follows ends the line.
      if (i + 1 < bytes.size() && bytes[i + 1] == '\n') continue;
      ++loc.line;
      line_start = i + 1;
    }
  }
  loc.column = static_cast<uint32_t>(offset - line_start + 1);
  return loc;
}

std::string describe_at(const char* p, const char* end) {
  if (p >= end) return "end of file";
  if (*p == '\n' || *p == '\r') return "end of line";
  std::string out;
  const char* q = p;
  while (q < end && !is_space(*q) && q - p < 40) {
    unsigned char c = static_cast<unsigned char>(*q);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
    ++q;
  }
  if (q < end && !is_space(*q)) out += "...";
  return "'" + out + "'";
}

} // namespace aam::detail
