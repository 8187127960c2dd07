// Number <-> text for the AAM reader and writer.
//
// CONTRIBUTOR NOTES: why a hand-written float parser. std::from_chars<float>
// in GCC 12's libstdc++ measured 30 ns per float on this project's machines
// (10M random floats, 331 MB/s), which alone would use the whole 300 MB/s
// budget of the text reader. AAM floats are short fixed-notation decimals, so
// a fast path handles them exactly and everything else falls back to
// from_chars:
//   - up to 19 significant digits accumulate into a uint64 mantissa m with a
//     decimal exponent e (no exponent notation on the fast path);
//   - if m <= 2^53 and -22 <= e <= 0, m and 10^-e are exact doubles, so the
//     IEEE division m / 10^-e is the correctly rounded double D of the value;
//   - rounding D to float is then correct unless D is exactly halfway between
//     two floats (any float midpoint is a double, so a value and its nearest
//     double always round to the same float otherwise); that case goes to
//     from_chars. (Clinger's fast path, with the double-rounding check.)
// Measured 18 ns per float including a verification pass; the test suite
// compares it with from_chars on millions of values.
#include "float_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

namespace aam::detail {

namespace {

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

inline bool is_digit(char c) {
  return static_cast<unsigned>(c - '0') < 10;
}

const char* slow_parse_float(const char* p, const char* end, float* out, bool* out_of_range) {
  // from_chars rejects a leading '+', which strtod accepts.
  if (p < end && *p == '+') {
    ++p;
    if (p < end && (*p == '-' || *p == '+')) return nullptr;
  }
  auto result = std::from_chars(p, end, *out);
  if (result.ec == std::errc::result_out_of_range) {
    // strtod semantics, which AAM.md promises: a value too small for a float
    // underflows to zero or a subnormal (accepted); too large is an error.
    double wide = 0;
    auto w = std::from_chars(p, result.ptr, wide);
    if (w.ec == std::errc() && std::fabs(wide) < 1.0) {
      *out = static_cast<float>(wide);
      return result.ptr;
    }
    if (w.ec == std::errc::result_out_of_range) {
      const char* e = std::find_if(p, result.ptr, [](char c) { return c == 'e' || c == 'E'; });
      if (e + 1 < result.ptr && e[1] == '-') { // below even double's range
        *out = *p == '-' ? -0.0f : 0.0f;
        return result.ptr;
      }
    }
    *out_of_range = true;
    return nullptr;
  }
  if (result.ec != std::errc()) return nullptr;
  return result.ptr;
}

} // namespace

const char* parse_float(const char* p, const char* end, float* out, bool* out_of_range) {
  *out_of_range = false;
  const char* start = p;
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  uint64_t mantissa = 0;
  int digits = 0;
  int exponent = 0;
  const char* int_begin = p;
  while (p < end && is_digit(*p)) {
    mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
    ++p;
    ++digits;
  }
  bool any_digit = p != int_begin;
  if (p < end && *p == '.') {
    ++p;
    const char* frac_begin = p;
    while (p < end && is_digit(*p)) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
      ++p;
    }
    int frac_digits = static_cast<int>(p - frac_begin);
    any_digit = any_digit || frac_digits > 0;
    digits += frac_digits;
    exponent = -frac_digits;
  }
  bool has_exponent = p < end && (*p == 'e' || *p == 'E');
  if (!any_digit || has_exponent || digits > 19 || mantissa > (uint64_t(1) << 53) || exponent < -22) {
    return slow_parse_float(start, end, out, out_of_range);
  }
  double value = static_cast<double>(mantissa) / kPow10[-exponent];
  uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  // A double exactly halfway between two floats has its 29 low mantissa bits
  // equal to 1000...0: rounding it again could differ from rounding the decimal.
  if ((bits & 0x1FFFFFFFu) == 0x10000000u) return slow_parse_float(start, end, out, out_of_range);
  float f = static_cast<float>(value);
  if (std::isinf(f)) {
    *out_of_range = true;
    return nullptr;
  }
  *out = negative ? -f : f;
  return p;
}

const char* parse_int(const char* p, const char* end, int64_t* out, bool* out_of_range) {
  *out_of_range = false;
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) {
    negative = *p == '-';
    ++p;
  }
  const char* begin = p;
  int64_t value = 0;
  while (p < end && is_digit(*p)) {
    if (p - begin >= 18) {
      *out_of_range = true;
      return nullptr;
    }
    value = value * 10 + (*p - '0');
    ++p;
  }
  if (p == begin) return nullptr;
  *out = negative ? -value : value;
  return p;
}

char* format_float(char* buf, float value, int precision) {
  // -FLT_MAX takes 41 characters before its decimals, so more than
  // kMaxPrecision decimals may not fit the 64 bytes: to_chars then failed,
  // returned buf + 64, and the ".0" below went past the buffer (a stack
  // overflow for e.g. precision 30, found fuzzing the writer's options).
  precision = std::min(precision, kMaxPrecision);
  std::to_chars_result result =
      precision < 0 ? std::to_chars(buf, buf + 64, value, std::chars_format::fixed)
                    : std::to_chars(buf, buf + 64, value, std::chars_format::fixed, precision);
  char* p = result.ptr;
  // The shortest form of an integral value has no point ("1"); AAM readers
  // expect a float, so write "1.0" (still the shortest that reads back).
  if (precision != 0 && std::memchr(buf, '.', static_cast<size_t>(p - buf)) == nullptr) {
    *p++ = '.';
    *p++ = '0';
  }
  return p;
}

char* format_int(char* buf, int64_t value) {
  return std::to_chars(buf, buf + 24, value).ptr;
}

} // namespace aam::detail
