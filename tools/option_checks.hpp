#pragma once
// CLI11 validators for the options whose values have a range or a shape: checked while the
// command line is parsed, so a bad value fails as "tfwarp: error: --option: ..." before any
// file is read.
#include <istream>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

namespace tfwarp {

// A finite number x with min <= x <= max (min < x when min_excluded); anything else fails with
// "<x> must be <rule>". A value that is not a number at all is left to CLI11's conversion.
struct NumberRange {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_excluded = false;
    std::string rule;  // e.g. "a positive number of seconds"
};
CLI::Validator finite_number(NumberRange range);

// A picture or video size given as WxH ("960x540", "640X480").
struct PixelSize {
    int width = 0, height = 0;
};
// Reads "WxH" from the whole of `text`; false (and `size` unchanged) when it is not that.
bool parse_pixel_size(const std::string& text, PixelSize& size);
// What CLI11 converts a --size value with (after pixel_size_in has checked it).
std::istream& operator>>(std::istream& in, PixelSize& size);
std::string to_string(const PixelSize& size);
// A WxH size within min .. max in both dimensions.
CLI::Validator pixel_size_in(PixelSize min, PixelSize max);

// A range of seconds given as BEGIN-END ("0.5-1.25"), 0 <= BEGIN < END.
struct SecondsRange {
    double begin = 0.0, end = 0.0;
};
// Reads "BEGIN-END" from the whole of `text`; false when it is not that or not increasing.
bool parse_seconds_range(const std::string& text, SecondsRange& range);
// What CLI11 converts such a value with (after seconds_range has checked it).
std::istream& operator>>(std::istream& in, SecondsRange& range);
// A BEGIN-END range; `of_what` ends the message ("seconds of the dub").
CLI::Validator seconds_range(const std::string& of_what);

}  // namespace tfwarp
