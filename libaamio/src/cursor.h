// A cursor over the bytes of an AAM file: whitespace, tokens, numbers,
// rest-of-line text. It tracks only a pointer; line and column are computed
// from the byte offset when a diagnostic needs them (locate), which keeps
// the hot loops free of bookkeeping.
#pragma once

#include "float_text.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace aam::detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}
inline bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

class Cursor {
public:
  explicit Cursor(std::string_view bytes)
      : begin_(bytes.data()), p_(bytes.data()), end_(bytes.data() + bytes.size()) {}

  const char* pos() const { return p_; }
  const char* end() const { return end_; }
  void set_pos(const char* p) { p_ = p; }
  size_t offset() const { return static_cast<size_t>(p_ - begin_); }
  size_t offset_of(const char* p) const { return static_cast<size_t>(p - begin_); }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  bool at_end() const { return p_ >= end_; }

  /// Skips spaces, tabs and line ends.
  void skip_space() {
    while (p_ < end_ && is_space(*p_))
      ++p_;
  }
  /// Skips spaces and tabs on the current line.
  void skip_blanks() {
    while (p_ < end_ && is_blank(*p_))
      ++p_;
  }
  /// True when only blanks remain before the line end (or end of file).
  bool at_line_end() {
    skip_blanks();
    return p_ >= end_ || *p_ == '\n' || *p_ == '\r';
  }
  /// Consumes one line end (CR LF, LF or CR) if the cursor is on one.
  void take_line_end() {
    if (p_ < end_ && *p_ == '\r') ++p_;
    if (p_ < end_ && *p_ == '\n') ++p_;
  }
  bool starts_with(std::string_view s) const {
    return remaining() >= s.size() && std::string_view(p_, s.size()) == s;
  }

  /// The next run of non-space bytes, after skipping space; not consumed.
  std::string_view peek_token() {
    skip_space();
    const char* q = p_;
    while (q < end_ && !is_space(*q))
      ++q;
    return {p_, static_cast<size_t>(q - p_)};
  }
  /// The next token on the current line only (empty at the line end).
  std::string_view peek_token_on_line() {
    skip_blanks();
    const char* q = p_;
    while (q < end_ && !is_space(*q))
      ++q;
    return {p_, static_cast<size_t>(q - p_)};
  }
  void advance(size_t n) { p_ += n; }

  /// The rest of the current line without its leading and trailing blanks;
  /// the line end is consumed.
  std::string_view take_rest_of_line() {
    skip_blanks();
    const char* q = p_;
    while (q < end_ && *q != '\n' && *q != '\r')
      ++q;
    const char* e = q;
    while (e > p_ && is_blank(e[-1]))
      --e;
    std::string_view text(p_, static_cast<size_t>(e - p_));
    p_ = q;
    take_line_end();
    return text;
  }

  // Number scanning. On success the cursor is after the number; the caller
  // checks the number ends at a separator.
  const char* scan_float(float* out, bool* out_of_range) const {
    return parse_float(p_, end_, out, out_of_range);
  }
  const char* scan_int(int64_t* out, bool* out_of_range) const {
    return parse_int(p_, end_, out, out_of_range);
  }

private:
  const char* begin_;
  const char* p_;
  const char* end_;
};

/// Line and column (from 1) of a byte offset. Text files count CR LF, LF and
/// lone CR as line ends; binary files only LF (their data holds stray CRs).
struct Location {
  uint32_t line = 1;
  uint32_t column = 1;
};
Location locate(std::string_view bytes, size_t offset, bool lf_only);

/// locate() for many offsets: one forward scan for offsets in increasing
/// order (calling locate() for each rescans from the start, quadratic in a
/// file with one warning per line). A smaller offset restarts the scan.
class Locator {
public:
  Locator(std::string_view bytes, bool lf_only) : bytes_(bytes), lf_only_(lf_only) {}
  Location at(size_t offset);

private:
  std::string_view bytes_;
  bool lf_only_;
  size_t pos_ = 0; ///< bytes before pos_ are counted in line_ / line_start_
  size_t line_start_ = 0;
  uint32_t line_ = 1;
};

/// A short printable description of what is at `p`: the token (at most 40
/// bytes, non-printable bytes as \xNN), or "end of line" / "end of file".
std::string describe_at(const char* p, const char* end);

/// `text` in single quotes for a message: at most `max_bytes` bytes (then
/// "..."), every byte outside printable ASCII as \xNN, so a message is one
/// short line and never carries a terminal escape sequence.
std::string quote_text(std::string_view text, size_t max_bytes = 40);

} // namespace aam::detail
