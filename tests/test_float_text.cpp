// The hand-written float parser and the shortest formatter (libaamio's
// internal float_text.h), against std::from_chars / std::to_chars / strtof /
// snprintf and against values derived by hand (exact float midpoints).
#include "float_text.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace aam::detail {
namespace {

uint32_t bits_of(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
float float_of(uint32_t b) {
  float f;
  std::memcpy(&f, &b, sizeof f);
  return f;
}

/// What a parse gave: how many bytes it took (-1 = no number), the value
/// bits, and whether it was out of range.
struct Parsed {
  long length = -1;
  uint32_t bits = 0;
  bool out_of_range = false;

  bool operator==(const Parsed& o) const {
    return length == o.length && out_of_range == o.out_of_range && (length < 0 || bits == o.bits);
  }
};

std::ostream& operator<<(std::ostream& os, const Parsed& p) {
  os << "{length " << p.length;
  if (p.length >= 0) os << ", value " << float_of(p.bits) << " (0x" << std::hex << p.bits << std::dec << ")";
  if (p.out_of_range) os << ", out of range";
  return os << "}";
}

Parsed ours(const std::string& s) {
  Parsed p;
  float f = -12345.0f; // poison
  bool oor = true;     // must be reset
  const char* e = parse_float(s.data(), s.data() + s.size(), &f, &oor);
  p.out_of_range = oor;
  if (e) {
    p.length = e - s.data();
    p.bits = bits_of(f);
  }
  return p;
}

/// The reference: std::from_chars, which takes no leading '+' (strtod does,
/// and so does the AAM reader), with strtod's rule for underflow (AAM.md
/// promises strtod syntax): a value too small for a float reads as zero or a
/// subnormal, as glibc's strtof rounds it, where from_chars says "out of range".
Parsed reference(const std::string& s) {
  Parsed p;
  size_t skip = 0;
  if (!s.empty() && s[0] == '+') {
    if (s.size() > 1 && (s[1] == '+' || s[1] == '-')) return p;
    skip = 1;
  }
  float f = 0;
  auto r = std::from_chars(s.data() + skip, s.data() + s.size(), f);
  if (r.ec == std::errc::result_out_of_range) {
    const std::string number(s.data() + skip, r.ptr);
    const float u = std::strtof(number.c_str(), nullptr);
    if (std::isfinite(u) && std::fabs(u) < 1.0f) {
      p.length = r.ptr - s.data();
      p.bits = bits_of(u);
      return p;
    }
    p.out_of_range = true;
    return p;
  }
  if (r.ec != std::errc()) return p;
  p.length = r.ptr - s.data();
  p.bits = bits_of(f);
  return p;
}

/// Compares with from_chars and, for finite in-range results, with glibc's
/// strtof (correctly rounded as well): a second, unrelated implementation.
void expect_same(const std::string& s, size_t* failures) {
  const Parsed a = ours(s), b = reference(s);
  if (!(a == b)) {
    if (++*failures <= 20) ADD_FAILURE() << "'" << s << "': parse_float " << a << ", from_chars " << b;
    return;
  }
  if (a.length > 0 && s.find_first_of("xXnNiI") == std::string::npos) {
    errno = 0;
    const std::string number = s.substr(0, static_cast<size_t>(a.length));
    const float c = std::strtof(number.c_str(), nullptr);
    if (errno == 0 && bits_of(c) != a.bits && ++*failures <= 20)
      ADD_FAILURE() << "'" << s << "': parse_float " << a << ", strtof " << c;
  }
}

std::string digits(std::mt19937_64& rng, int n) {
  std::string s;
  for (int i = 0; i < n; ++i)
    s += static_cast<char>('0' + rng() % 10);
  return s;
}

std::string random_sign(std::mt19937_64& rng) {
  switch (rng() % 6) {
  case 0:
  case 1: return "-";
  case 2: return "+";
  default: return "";
  }
}

TEST(ParseFloat, ShortDecimalsMatchFromChars) {
  std::mt19937_64 rng(1);
  size_t failures = 0;
  for (int i = 0; i < 3'000'000; ++i) {
    // Exporter style: up to 4 integer digits, 1 to 4 decimals.
    std::string s = random_sign(rng) + std::to_string(rng() % 10000) + "." + digits(rng, 1 + int(rng() % 4));
    expect_same(s, &failures);
  }
  EXPECT_EQ(failures, 0u);
}

TEST(ParseFloat, TenDecimalsMatchFromChars) {
  std::mt19937_64 rng(2);
  size_t failures = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    std::string s = random_sign(rng) + std::to_string(rng() % 1000) + "." + digits(rng, 10);
    expect_same(s, &failures);
  }
  EXPECT_EQ(failures, 0u);
}

TEST(ParseFloat, LongDigitStringsMatchFromChars) {
  // 17 to 25 significant digits, the point anywhere (or nowhere), leading
  // zeros sometimes: around the 19-digit and 2^53 limits of the fast path.
  std::mt19937_64 rng(3);
  size_t failures = 0;
  for (int i = 0; i < 1'000'000; ++i) {
    const int n = 17 + int(rng() % 9);
    std::string d = digits(rng, n);
    const size_t point = rng() % (d.size() + 2);
    if (point <= d.size()) d.insert(point, ".");
    if (rng() % 4 == 0) d = "0.0000" + digits(rng, n);
    expect_same(random_sign(rng) + d, &failures);
  }
  EXPECT_EQ(failures, 0u);
}

TEST(ParseFloat, ExponentsMatchFromChars) {
  std::mt19937_64 rng(4);
  size_t failures = 0;
  const char* forms[] = {"e", "E", "e+", "e-", "E-"};
  for (int i = 0; i < 1'000'000; ++i) {
    std::string s = random_sign(rng) + digits(rng, 1 + int(rng() % 9));
    if (rng() % 2) s.insert(1 + rng() % (s.size() - (s[0] == '-' || s[0] == '+' ? 1 : 0)), ".");
    s += forms[rng() % 5] + std::to_string(rng() % 50);
    expect_same(s, &failures);
  }
  for (const char* s : {"1e", "1e+", "1e-", "1.5e", "2E", ".5e3", "5.e-3", "1e0", "1e-0", "1e38", "1e39",
                        "3.4028234e38", "1e-38", "1e-45", "1e-46", "7e-46", "8e-46", "1e-400", "1e400"})
    expect_same(s, &failures);
  EXPECT_EQ(failures, 0u);
}

TEST(ParseFloat, SubnormalsMatchFromChars) {
  std::mt19937_64 rng(5);
  size_t failures = 0;
  char buf[128];
  for (int i = 0; i < 300'000; ++i) {
    const float f = float_of(static_cast<uint32_t>(1 + rng() % 0x007FFFFF)); // every subnormal
    // Shortest scientific, 9 significant digits, and fixed notation.
    auto r = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::scientific);
    expect_same(std::string(buf, r.ptr), &failures);
    std::snprintf(buf, sizeof buf, "%.8e", double(f));
    expect_same(buf, &failures);
    std::snprintf(buf, sizeof buf, "%.60f", double(f));
    expect_same(buf, &failures);
  }
  // Around half the smallest subnormal (7.00649e-46) and around FLT_MIN.
  for (const char* s :
       {"0.0000000000000000000000000000000000000000000007",
        "0.00000000000000000000000000000000000000000000071",
        "0.0000000000000000000000000000000000000000000001", "0.000000000000000000000000000000000000011754942",
        "0.000000000000000000000000000000000000011754944"})
    expect_same(s, &failures);
  EXPECT_EQ(failures, 0u);
}

TEST(ParseFloat, HugeValuesMatchFromChars) {
  size_t failures = 0;
  for (const char* s :
       {"340282346638528859811704183484516925440", // FLT_MAX exactly
        "340282346638528859811704183484516925440.0", "340282356779733661637539395458142568447",
        "340282356779733661637539395458142568448", // midpoint to 2^128: overflows (even)
        "340282356779733661637539395458142568449", "1000000000000000000000000000000000000000", "3.4028235e38",
        "3.40282356e38", "3.4028236e38", "-3.4028236e38", "99999999999999999999", "18446744073709551615",
        "18446744073709551616", "9007199254740993", "9007199254740992.5"})
    expect_same(s, &failures);
  EXPECT_EQ(failures, 0u);
  EXPECT_TRUE(ours("3.4028236e38").out_of_range);
  EXPECT_TRUE(ours("1e39").out_of_range);
  EXPECT_EQ(ours("3.4028235e38").bits, bits_of(FLT_MAX));
}

TEST(ParseFloat, SignsAndPointsAsStrtodTakesThem) {
  size_t failures = 0;
  for (const char* s : {"+1.5", "+0.25", "+.5",    "-.5",  ".5",   "5.",   "-5.",
                        "+5.",  "0",     "-0",     "+0",   "-0.0", "00.5", "0000000000000000000000001.5",
                        ".",    "-",     "+",      "+-1",  "-+1",  "--1",  "++1",
                        "",     "e5",    ".e5",    "-.e5", "abc",  " 1",   "1..2",
                        "0.5x", "1,5",   "-1.#IND"})
    expect_same(s, &failures);
  EXPECT_EQ(failures, 0u);
  // The parts the reader relies on, by hand.
  EXPECT_EQ(ours("+.5"), (Parsed{3, bits_of(0.5f), false}));
  EXPECT_EQ(ours("-0.0").bits, bits_of(-0.0f));
  EXPECT_EQ(ours("1..2").length, 2);    // "1." then the caller sees '.'
  EXPECT_EQ(ours("0.5x").length, 3);    // the caller sees 'x'
  EXPECT_EQ(ours("-1.#IND").length, 3); // "-1." then '#': the reader names MSVC's NaN
  EXPECT_EQ(ours("+-1").length, -1);
  EXPECT_EQ(ours(".").length, -1);
  EXPECT_EQ(ours("").length, -1);
}

TEST(ParseFloat, NanAndInfinityParseSoTheCallerCanNameThem) {
  for (const char* s : {"nan", "NaN", "-nan", "nan(123)"}) {
    float f = 0;
    bool oor = true;
    const char* e = parse_float(s, s + std::strlen(s), &f, &oor);
    ASSERT_NE(e, nullptr) << s;
    EXPECT_TRUE(std::isnan(f)) << s;
    EXPECT_FALSE(oor);
  }
  for (const char* s : {"inf", "-inf", "infinity", "+inf"}) {
    float f = 0;
    bool oor = true;
    const char* e = parse_float(s, s + std::strlen(s), &f, &oor);
    ASSERT_NE(e, nullptr) << s;
    EXPECT_TRUE(std::isinf(f)) << s;
    EXPECT_EQ(e, s + std::strlen(s)) << s;
  }
}

TEST(ParseFloat, StopsAtTheEndPointer) {
  // The buffer goes on with digits; the parse must not look past `end`.
  const std::string s = "123.4567e5";
  float f = 0;
  bool oor = false;
  EXPECT_EQ(parse_float(s.data(), s.data() + 3, &f, &oor), s.data() + 3);
  EXPECT_EQ(f, 123.0f);
  EXPECT_EQ(parse_float(s.data(), s.data() + 6, &f, &oor), s.data() + 6);
  EXPECT_EQ(f, 123.45f);
  EXPECT_EQ(parse_float(s.data(), s.data() + 9, &f, &oor), s.data() + 8); // "e" without digits is not taken
  EXPECT_EQ(f, 123.4567f);
  EXPECT_EQ(parse_float(s.data(), s.data(), &f, &oor), nullptr);
}

/// The exact decimal expansion of a double in fixed notation (glibc's printf
/// prints exact digits), without trailing zeros.
std::string exact_decimal(double d) {
  char buf[400];
  std::snprintf(buf, sizeof buf, "%.200f", d);
  std::string s = buf;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s;
}

TEST(ParseFloat, ExactMidpointsRoundToEven) {
  // The midpoint of two adjacent floats is a double, so its exact decimal is
  // finite. Round-to-nearest-even picks the float whose last mantissa bit is
  // 0; anything above the midpoint picks the upper float, anything below the
  // lower one. Magnitudes 2^-30 .. 2^60 cover fast-path midpoints (at most 19
  // digits, 22 decimals: floats from about 2^8 on) and long ones.
  std::mt19937_64 rng(6);
  size_t checked = 0, short_ones = 0;
  for (int i = 0; i < 200'000; ++i) {
    const uint32_t exponent = 127 - 30 + static_cast<uint32_t>(rng() % 90);
    const uint32_t lo_bits = (exponent << 23) | static_cast<uint32_t>(rng() % 0x7FFFFF);
    const float lo = float_of(lo_bits), hi = float_of(lo_bits + 1);
    const double mid = (double(lo) + double(hi)) / 2; // exact: 25 bits
    const bool negative = rng() % 2;
    const std::string sign = negative ? "-" : "";
    const std::string m = exact_decimal(mid);
    const float even = (lo_bits & 1) == 0 ? lo : hi;
    const float down = negative ? -lo : lo, up = negative ? -hi : hi, tie = negative ? -even : even;
    ASSERT_EQ(ours(sign + m).bits, bits_of(tie)) << sign << m;
    // Just above: one more digit; just below: the last digit cut off (the
    // exact expansion of a dyadic fraction ends in 5).
    const std::string above = m.find('.') == std::string::npos ? m + ".0000000001" : m + "0000001";
    ASSERT_EQ(ours(sign + above).bits, bits_of(up)) << sign << above;
    if (m.find('.') != std::string::npos) {
      ASSERT_EQ(m.back(), '5');
      const std::string below = m.substr(0, m.size() - 1);
      ASSERT_EQ(ours(sign + below).bits, bits_of(down)) << sign << below;
    } else {
      // An integral midpoint (floats of 2^24 and more): 0.1 below it.
      const std::string below = std::to_string(static_cast<long long>(mid) - 1) + ".9";
      ASSERT_EQ(ours(sign + below).bits, bits_of(down)) << sign << below;
    }
    size_t significant = m.size() - (m.find('.') != std::string::npos ? 1 : 0);
    short_ones += significant <= 19;
    ++checked;
  }
  EXPECT_EQ(checked, 200'000u);
  EXPECT_GT(short_ones, 10'000u) << "too few midpoints on the fast path";
}

TEST(ParseFloat, DecimalsNextToAMidpointRoundAwayFromIt) {
  // The fast path's double-rounding trap: a 16-digit decimal x within half a
  // double spacing of a float midpoint M (but not equal to it) has M as its
  // nearest double, and rounding M to float again would pick the even
  // neighbour, wrong half of the time. Here M lies in [1, 64), x is M rounded
  // to 16 significant digits (below 2^53, so x is on the fast path), and the
  // right float is the neighbour on x's side of M.
  std::mt19937_64 rng(12);
  char buf[64];
  size_t close = 0;
  for (int i = 0; i < 300'000; ++i) {
    const uint32_t exponent = 127 + static_cast<uint32_t>(rng() % 6);
    const uint32_t lo_bits = (exponent << 23) | static_cast<uint32_t>(rng() % 0x7FFFFF);
    const float lo = float_of(lo_bits), hi = float_of(lo_bits + 1);
    const double mid = (double(lo) + double(hi)) / 2;
    const int decimals = mid < 10 ? 15 : 14;
    std::snprintf(buf, sizeof buf, "%.*f", decimals, mid);
    const std::string x = buf;
    std::string exact = exact_decimal(mid);
    std::string padded = x + std::string(exact.size() > x.size() ? exact.size() - x.size() : 0, '0');
    exact += std::string(padded.size() - exact.size(), '0');
    ASSERT_NE(padded, exact);          // M needs more than 16 digits
    const bool above = padded > exact; // same integer part, same length: text order is numeric order
    ASSERT_EQ(ours(x).bits, bits_of(above ? hi : lo)) << x << " next to the midpoint " << exact_decimal(mid);
    ASSERT_EQ(ours("-" + x).bits, bits_of(above ? -hi : -lo));
    // How many are closer than half a double spacing (where the trap is).
    const double spacing = std::nextafter(mid, INFINITY) - mid;
    close += std::fabs(std::strtod(x.c_str(), nullptr) - mid) == 0 && spacing > 0;
  }
  EXPECT_GT(close, 10'000u) << "too few decimals whose nearest double is the midpoint itself";
}

TEST(ParseFloat, RandomFloatsInShortestAndNineDigitFormsMatch) {
  // Every finite float pattern, written the ways files and printf write them.
  std::mt19937_64 rng(7);
  size_t failures = 0;
  char buf[128];
  for (int i = 0; i < 1'000'000; ++i) {
    const float f = float_of(static_cast<uint32_t>(rng()));
    if (!std::isfinite(f)) continue;
    auto r = std::to_chars(buf, buf + sizeof buf, f);
    expect_same(std::string(buf, r.ptr), &failures);
    std::snprintf(buf, sizeof buf, "%.9g", double(f));
    expect_same(buf, &failures);
    if (std::fabs(f) < 1e12f && std::fabs(f) > 1e-6f) {
      std::snprintf(buf, sizeof buf, "%.12f", double(f));
      expect_same(buf, &failures);
    }
  }
  EXPECT_EQ(failures, 0u);
}

// ---- parse_int ------------------------------------------------------------------

TEST(ParseInt, DigitsSignsAndLimits) {
  auto parse = [](const std::string& s, int64_t* v, bool* oor) -> long {
    const char* e = parse_int(s.data(), s.data() + s.size(), v, oor);
    return e ? e - s.data() : -1;
  };
  int64_t v = 0;
  bool oor = false;
  EXPECT_EQ(parse("0", &v, &oor), 1);
  EXPECT_EQ(v, 0);
  EXPECT_EQ(parse("-17 ", &v, &oor), 3);
  EXPECT_EQ(v, -17);
  EXPECT_EQ(parse("+42", &v, &oor), 3);
  EXPECT_EQ(v, 42);
  EXPECT_EQ(parse("4000000000", &v, &oor), 10);
  EXPECT_EQ(v, 4000000000);
  EXPECT_EQ(parse("12a", &v, &oor), 2);
  EXPECT_EQ(v, 12);
  EXPECT_EQ(parse("999999999999999999", &v, &oor), 18); // 18 digits: the most it takes
  EXPECT_EQ(v, 999999999999999999);
  EXPECT_FALSE(oor);
  EXPECT_EQ(parse("1000000000000000000", &v, &oor), -1); // 19 digits
  EXPECT_TRUE(oor);
  EXPECT_EQ(parse("-99999999999999999999999", &v, &oor), -1);
  EXPECT_TRUE(oor);
  for (const char* s : {"", "-", "+", "x1", "-+1", " 1"}) {
    EXPECT_EQ(parse(s, &v, &oor), -1) << "'" << s << "'";
    EXPECT_FALSE(oor) << "'" << s << "'";
  }
}

TEST(ParseInt, MatchesFromCharsOnRandomInputs) {
  std::mt19937_64 rng(8);
  for (int i = 0; i < 200'000; ++i) {
    const int64_t x = static_cast<int64_t>(rng() % 2'000'000'000'000ull) - 1'000'000'000'000;
    const std::string s = std::to_string(x);
    int64_t v = 0;
    bool oor = false;
    ASSERT_EQ(parse_int(s.data(), s.data() + s.size(), &v, &oor), s.data() + s.size()) << s;
    ASSERT_EQ(v, x);
  }
}

// ---- format_float -----------------------------------------------------------------

std::string format(float f, int precision = -1) {
  char buf[64];
  return std::string(buf, format_float(buf, f, precision));
}

float read_back(const std::string& s) {
  float f = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), f);
  EXPECT_EQ(r.ptr, s.data() + s.size()) << s;
  EXPECT_EQ(r.ec, std::errc()) << s;
  return f;
}

/// `s` plus (up) or minus (down) one unit of its last digit, in magnitude:
/// decimal text arithmetic, the sign kept.
std::string step_last_digit(std::string s, bool up) {
  size_t i = s.size();
  while (i-- > 0) {
    if (s[i] == '.' || s[i] == '-') continue;
    if (up) {
      if (s[i] == '9') {
        s[i] = '0';
        continue;
      }
      ++s[i];
      return s;
    }
    if (s[i] == '0') {
      s[i] = '9';
      continue;
    }
    --s[i];
    return s;
  }
  // Carried out of the first digit (only "up" can): prefix a 1.
  const size_t first = s[0] == '-' ? 1 : 0;
  s.insert(first, "1");
  return s;
}

TEST(FormatFloat, KnownValues) {
  EXPECT_EQ(format(0.0f), "0.0");
  EXPECT_EQ(format(-0.0f), "-0.0");
  EXPECT_EQ(format(1.0f), "1.0");
  EXPECT_EQ(format(0.5f), "0.5");
  EXPECT_EQ(format(0.1f), "0.1");
  EXPECT_EQ(format(-2.25f), "-2.25");
  EXPECT_EQ(format(100.0f), "100.0");
  EXPECT_EQ(format(16777216.0f), "16777216.0");
  EXPECT_EQ(format(1.0f / 3.0f), "0.33333334");
  // Fixed notation pads 3.4028235e38 to 39 digits; at equal length the exact
  // value (closest) wins.
  EXPECT_EQ(format(FLT_MAX), "340282346638528859811704183484516925440.0");
  EXPECT_EQ(format(std::numeric_limits<float>::denorm_min()), "0." + std::string(44, '0') + "1"); // 1e-45
  EXPECT_EQ(format(1.5f, 4), "1.5000");
  EXPECT_EQ(format(-0.0f, 4), "-0.0000");
  EXPECT_EQ(format(0.1f, 10), "0.1000000015"); // 0.100000001490116...
  EXPECT_EQ(format(2.5f, 1), "2.5");
  EXPECT_EQ(format(FLT_MAX, 20), "340282346638528859811704183484516925440." + std::string(20, '0'));
}

TEST(FormatFloat, ShortestReadsBackBitIdenticalWithoutExponent) {
  std::mt19937_64 rng(9);
  size_t failures = 0, checked = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    const float f = float_of(static_cast<uint32_t>(rng()));
    if (!std::isfinite(f)) continue;
    const std::string s = format(f);
    ++checked;
    const bool shape = s.find_first_not_of("-0123456789.") == std::string::npos &&
                       std::count(s.begin(), s.end(), '.') == 1 && s.back() != '.' && s[0] != '.';
    float ours_back = 0;
    bool oor = false;
    const char* e = parse_float(s.data(), s.data() + s.size(), &ours_back, &oor);
    if (!shape || bits_of(read_back(s)) != bits_of(f) || e != s.data() + s.size() ||
        bits_of(ours_back) != bits_of(f)) {
      if (++failures <= 20) ADD_FAILURE() << std::hexfloat << f << " -> '" << s << "'";
    }
  }
  EXPECT_GT(checked, 1'900'000u);
  EXPECT_EQ(failures, 0u);
}

TEST(FormatFloat, ShortestIsShortest) {
  // With k > 1 decimals, neither neighbour with k-1 decimals (the value cut
  // to k-1 decimals, and that plus one unit) reads back to the same float;
  // an integral value is written with ".0" and nothing shorter exists.
  std::mt19937_64 rng(10);
  size_t failures = 0;
  for (int i = 0; i < 300'000; ++i) {
    const float f = float_of(static_cast<uint32_t>(rng()));
    if (!std::isfinite(f)) continue;
    const std::string s = format(f);
    const size_t dot = s.find('.');
    const size_t decimals = s.size() - dot - 1;
    if (decimals == 1 && s.back() == '0') {
      if (std::trunc(f) != f && ++failures <= 20) ADD_FAILURE() << s << " is not integral";
      continue;
    }
    const std::string cut = s.substr(0, s.size() - 1); // toward zero
    std::string shorter[2] = {cut, step_last_digit(cut, true)};
    for (std::string& c : shorter) {
      if (c.back() == '.') c.pop_back();
      if (bits_of(read_back(c)) == bits_of(f) && ++failures <= 20)
        ADD_FAILURE() << "'" << s << "' has a shorter form '" << c << "'";
    }
  }
  EXPECT_EQ(failures, 0u);
}

TEST(FormatFloat, FixedPrecisionMatchesPrintf) {
  std::mt19937_64 rng(11);
  size_t failures = 0;
  char buf[128];
  for (int i = 0; i < 500'000; ++i) {
    const float f = float_of(static_cast<uint32_t>(rng()));
    if (!std::isfinite(f) || std::fabs(f) > 1e20f) continue;
    const int precision = 1 + static_cast<int>(rng() % 12);
    std::snprintf(buf, sizeof buf, "%.*f", precision, double(f));
    const std::string s = format(f, precision);
    if (s != buf && ++failures <= 20) ADD_FAILURE() << "'" << s << "' vs printf '" << buf << "'";
  }
  EXPECT_EQ(failures, 0u);
}

// Fixed notation of -FLT_MAX with 25 or more decimals needs more than the
// documented 64 bytes; format_float clamps the precision to kMaxPrecision
// (20) so that it never writes past them.
TEST(FormatFloat, LargePrecisionIsClampedInsideTheBuffer) {
  for (float v : {FLT_MAX, -FLT_MAX, 1e30f, -0.5f}) {
    for (int precision : {kMaxPrecision, kMaxPrecision + 1, 30, 100, 1000}) {
      char buf[64 + 16];
      std::memset(buf, 'Z', sizeof buf);
      char* end = format_float(buf, v, precision);
      ASSERT_LE(end - buf, 64) << v << " with " << precision;
      for (size_t i = 64; i < sizeof buf; ++i)
        ASSERT_EQ(buf[i], 'Z') << "byte " << i << " written for " << v << " with " << precision;
      const std::string s(buf, end);
      EXPECT_EQ(s, format(v, kMaxPrecision));
      EXPECT_EQ(s.size() - s.find('.') - 1, 20u) << s;
    }
  }
  EXPECT_EQ(format(-FLT_MAX, 1000), "-340282346638528859811704183484516925440." + std::string(20, '0'));
}

} // namespace
} // namespace aam::detail
