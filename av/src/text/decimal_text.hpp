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

// Most digits after the point write_fixed writes: a float times 10^8 is an exact double (24
// bits times 27), so the rounding below is exact.
constexpr int kMaxFixedDecimals = 8;

// v rounded to `decimals` (1 .. kMaxFixedDecimals) digits after the point, to nearest with
// ties to even (printf("%.*f")'s digits), then trailing zeros and a bare point dropped:
// "12.5", "3", "-0.25"; a value that rounds to zero is "0". |v| of 2^32 or more is written by
// write_shortest. `out` holds kMaxShortestChars chars; returns the end. `v` must be finite.
char* write_fixed(char* out, float v, int decimals);

// values[0 .. n) separated by single spaces and followed by `last`, value i by write_fixed
// with decimals[i] digits, or by write_shortest where decimals[i] is below 1; `out` holds
// n x (kMaxShortestChars + 1) chars. Returns the end, or nullptr when a value is not finite.
char* write_row(char* out, const float* values, const signed char* decimals, std::size_t n, char last);

// The double that the float's shortest text reads as (strtod of write_shortest's text): 0.1f
// gives the double 0.1, not 0.100000001490116.
double shortest_decimal_value(float v);

// Reads a plain decimal number at `first` ("-12.345", ".0083", "7", "-0", at most 19 digits,
// no exponent, no '+') exactly as std::from_chars would (the nearest double). Returns the end
// of the number, or nullptr when the text is not in that form or the value cannot be rounded
// in double arithmetic exactly (more than 2^53 in its digits, more than 22 decimals): the
// caller then uses from_chars. Stops at the first character that is not part of the number.
const char* parse_plain_decimal(const char* first, const char* last, double& value);
// The same, with the number of digits after the point in `decimals` (0 for "7").
const char* parse_plain_decimal(const char* first, const char* last, double& value, int& decimals);

// Digits after the point of the value a number text prints, its exponent counted: "1.25" 2,
// "7" 0, "1e-05" 5, "1.5e2" 0, "2.5E-3" 4. For text that from_chars reads as a number.
int printed_decimals(const char* first, const char* last);

}  // namespace text
}  // namespace av
