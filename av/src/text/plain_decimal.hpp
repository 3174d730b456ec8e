#pragma once
// The two number forms that make up nearly all of a motion file, read and written eight
// characters at a time: a plain decimal of at most seven digits either side of the point
// ("-123.4567"), and a float with a few fixed decimals. They stand in front of fast_float and
// fmt (text/number_text.cpp), which do every other form: on a motion file of tens of millions
// of numbers their general paths cost more per number (bench/RESULTS.md, motion
// speed). Each gives exactly what the general path gives, or declines.
#include <cstdint>

namespace av {
namespace text {
namespace plain {

// Reads "-ddd.ddd" (1 to 7 digits before the point, 0 to 7 after it, at least one digit, no
// exponent) at p, when at least 16 chars are readable there. Returns the end and sets value
// (the nearest double, as fast_float gives) and decimals; nullptr when the text is not in that
// form.
const char* read(const char* p, const char* last, double& value, int& decimals);

// v with `decimals` (1 .. 7) digits after the point as write_fixed writes it, when v rounded
// to them has at most 8 digits; returns the end, or nullptr to decline. Touches at most 18
// chars at out.
char* write_fixed(char* out, float v, int decimals);

}  // namespace plain
}  // namespace text
}  // namespace av
