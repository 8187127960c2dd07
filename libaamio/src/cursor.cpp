// Positions and descriptions for diagnostics (see cursor.h).
#include "cursor.h"

#include <algorithm>

namespace aam::detail {

Location locate(std::string_view bytes, size_t offset, bool lf_only) {
  return Locator(bytes, lf_only).at(offset);
}

Location Locator::at(size_t offset) {
  offset = std::min(offset, bytes_.size());
  if (offset < pos_) *this = Locator(bytes_, lf_only_);
  for (; pos_ < offset; ++pos_) {
    char c = bytes_[pos_];
    if (c == '\n') {
      ++line_;
      line_start_ = pos_ + 1;
    } else if (c == '\r' && !lf_only_) {
      // CR LF counts once: the LF that follows ends the line.
      if (pos_ + 1 < bytes_.size() && bytes_[pos_ + 1] == '\n') continue;
      ++line_;
      line_start_ = pos_ + 1;
    }
  }
  Location loc;
  loc.line = line_;
  loc.column = static_cast<uint32_t>(offset - line_start_ + 1);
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
