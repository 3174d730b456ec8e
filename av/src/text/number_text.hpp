#pragma once
// Decimal text of numbers for the motion text formats (BVH, CSV): fmt gives the digits (the
// shortest that read back exactly, by its Dragonbox; integers), fast_float reads them; both
// ignore the process locale. The layout is std::to_chars', which the files tfwarp has always
// written use.
#include <cstddef>

namespace av {
namespace text {

// Longest text write_shortest and write_fixed write, sign and exponent included.
constexpr std::size_t kMaxShortestChars = 32;

// The shortest decimal text that reads back as exactly `v` (as a float for a float), with
// std::to_chars' layout: fixed or exponent notation, whichever is shorter (fixed on a tie),
// a whole number in fixed notation written exactly ("123456792", not "123456790"), two
// exponent digits at least ("1e-05"), "-0" for negative zero. `out` holds kMaxShortestChars
// chars; returns the end of the text. `v` must be finite.
char* write_shortest(char* out, float v);
char* write_shortest(char* out, double v);

// Most digits after the point write_fixed writes; more than that, a file gets the shortest
// text instead.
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

// The double that the float's shortest text reads as: 0.1f gives the double 0.1, not
// 0.100000001490116.
double shortest_decimal_value(float v);

// Reads the number at `first` as std::from_chars does (general format: "-12.345", ".0083",
// "1e-05", "inf"; no leading '+' or space), the nearest double, and the digits after the point
// it prints (printed_decimals). Returns the end of the number, or nullptr when there is none.
const char* parse_number(const char* first, const char* last, double& value, int& decimals);

// Digits after the point of the value a number text prints, its exponent counted: "1.25" 2,
// "7" 0, "1e-05" 5, "1.5e2" 0, "2.5E-3" 4. For text that parse_number reads as a number.
int printed_decimals(const char* first, const char* last);

}  // namespace text
}  // namespace av
