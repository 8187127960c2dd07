// Number <-> text for the AAM reader and writer.
#pragma once

#include <cstdint>

namespace aam::detail {

/// Parses a decimal float at [p, end) the way strtod would (sign, digits,
/// point, exponent; also "nan"/"inf" so the caller can name them), rounded
/// correctly to float. Returns the end of the number, or nullptr when there
/// is no number or it is out of float range (`*out_of_range` tells which).
const char* parse_float(const char* p, const char* end, float* out, bool* out_of_range);

/// Parses an optionally signed decimal integer into int64 (no overflow:
/// more than 18 digits counts as out of range).
const char* parse_int(const char* p, const char* end, int64_t* out, bool* out_of_range);

/// The most decimals format_float writes: with the sign and the 39 digits of
/// FLT_MAX, 20 decimals still fit its 64-char buffer. (A float needs at most
/// 9 significant digits to read back; precision < 0 gives the shortest.)
inline constexpr int kMaxPrecision = 20;

/// Writes a float in fixed notation: the shortest text that reads back to the
/// same float (precision < 0), or exactly `precision` decimals (at most
/// kMaxPrecision; more are clamped). Has a decimal point and at least one
/// decimal ("1.0", "-0.0") unless precision is 0. Returns the end.
/// Must: `buf` must hold at least 64 chars (fixed notation of FLT_MAX is 40).
char* format_float(char* buf, float value, int precision);

/// Writes a decimal integer. Must: `buf` must hold 24 chars.
char* format_int(char* buf, int64_t value);

} // namespace aam::detail
