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

std::string quote_text(std::string_view text, size_t max_bytes) {
  std::string out = "'";
  static const char kHex[] = "0123456789abcdef";
  const size_t n = std::min(text.size(), max_bytes);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (text.size() > n) out += "...";
  return out + "'";
}

std::string describe_at(const char* p, const char* end) {
  if (p >= end) return "end of file";
  if (*p == '\n' || *p == '\r') return "end of line";
  const char* q = p;
  // note: one byte past the 40 shown, so quote_text knows to add "...".
  while (q < end && !is_space(*q) && q - p <= 40)
    ++q;
  return quote_text(std::string_view(p, static_cast<size_t>(q - p)), 40);
}

} // namespace aam::detail
