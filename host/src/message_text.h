// Text from a command line or a pipeline file inside a message: quoted, at
// most 60 bytes, every byte outside printable ASCII as \xNN, so a message
// stays one short line that carries no terminal escape (internal to host/).
#pragma once

#include <string>
#include <string_view>

namespace aam::host_detail {

/// `text` without quotes, made safe as quoted() makes it.
inline std::string escaped(std::string_view text) {
  constexpr size_t kMax = 60;
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < text.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (text.size() > kMax) out += "...";
  return out;
}

/// `text` in single quotes, made safe.
inline std::string quoted(std::string_view text) {
  return "'" + escaped(text) + "'";
}

} // namespace aam::host_detail
