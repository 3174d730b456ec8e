#pragma once
// Decimal text of floating-point numbers, fast, for the motion text formats (BVH, CSV): a
// motion file is tens of millions of numbers, and std::to_chars / std::from_chars cost 40-80 ns
// each here. These give exactly what the standard functions give (same characters, same values)
// and fall back to them outside the cases they handle exactly.
#include <cstddef>

namespace av {
namespace text {

// Longest text write_shortest writes, sign and exponent included.
constexpr std::size_t kMaxShortestChars = 32;

// The shortest decimal text that reads back as exactly `v` (from_chars / strtod for a double,
// strtof for a float), the same characters as std::to_chars(out, out + kMaxShortestChars, v):
// the digits closest to `v` among the shortest, fixed or exponent notation, whichever is
// shorter (fixed on a tie), "-0" for negative zero. `out` holds kMaxShortestChars chars;
// returns the end of the text. `v` must be finite.
char* write_shortest(char* out, float v);
char* write_shortest(char* out, double v);

// values[0 .. n) as write_shortest writes them, separated by single spaces and followed by
// `last` (a row of a motion file); `out` holds n x (kMaxShortestChars + 1) chars. Returns the
// end, or nullptr (nothing meaningful written) when a value is not finite.
char* write_shortest_row(char* out, const float* values, std::size_t n, char last);

// The double that the float's shortest text reads as (strtod of write_shortest's text): 0.1f
// gives the double 0.1, not 0.100000001490116.
double shortest_decimal_value(float v);

// Reads a plain decimal number at `first` ("-12.345", ".0083", "7", "-0", at most 19 digits,
// no exponent, no '+') exactly as std::from_chars would (the nearest double). Returns the end
// of the number, or nullptr when the text is not in that form or the value cannot be rounded
// in double arithmetic exactly (more than 2^53 in its digits, more than 22 decimals): the
// caller then uses from_chars. Stops at the first character that is not part of the number.
const char* parse_plain_decimal(const char* first, const char* last, double& value);

}  // namespace text
}  // namespace av
