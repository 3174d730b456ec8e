#include "option_checks.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <utility>

namespace tfwarp {

CLI::Validator finite_number(NumberRange range) {
    return CLI::Validator(
        [range](std::string& text) {
            double x = 0.0;
            if (!CLI::detail::lexical_cast(text, x)) return std::string();
            const bool above = range.min_excluded ? x > range.min : x >= range.min;
            if (std::isfinite(x) && above && x <= range.max) return std::string();
            return text + " must be " + range.rule;
        },
        "");
}

bool parse_pixel_size(const std::string& text, PixelSize& size) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
        return false;
    size = PixelSize{w, h};
    return true;
}

std::istream& operator>>(std::istream& in, PixelSize& size) {
    const std::string text(std::istreambuf_iterator<char>(in), {});
    if (!parse_pixel_size(text, size)) in.setstate(std::ios::failbit);
    return in;
}

std::string to_string(const PixelSize& size) {
    return std::to_string(size.width) + "x" + std::to_string(size.height);
}

CLI::Validator pixel_size_in(PixelSize min, PixelSize max) {
    return CLI::Validator(
        [min, max](std::string& text) {
            PixelSize s;
            if (!parse_pixel_size(text, s)) return text + ": expected WxH, e.g. " + to_string(min);
            if (s.width < min.width || s.height < min.height || s.width > max.width || s.height > max.height)
                return text + " is outside " + to_string(min) + " .. " + to_string(max);
            return std::string();
        },
        "");
}

bool parse_seconds_range(const std::string& text, SecondsRange& range) {
    const auto dash = text.find('-', 1);  // a leading '-' is the sign of BEGIN
    if (dash == std::string::npos) return false;
    const std::string a = text.substr(0, dash), b = text.substr(dash + 1);
    char* end = nullptr;
    const double begin = std::strtod(a.c_str(), &end);
    if (end == a.c_str() || *end != '\0') return false;
    const double finish = std::strtod(b.c_str(), &end);
    if (end == b.c_str() || *end != '\0') return false;
    if (!(finish > begin) || begin < 0) return false;
    range = SecondsRange{begin, finish};
    return true;
}

std::istream& operator>>(std::istream& in, SecondsRange& range) {
    const std::string text(std::istreambuf_iterator<char>(in), {});
    if (!parse_seconds_range(text, range)) in.setstate(std::ios::failbit);
    return in;
}

CLI::Validator seconds_range(const std::string& of_what) {
    return CLI::Validator(
        [of_what](std::string& text) {
            SecondsRange range;
            return parse_seconds_range(text, range)
                       ? std::string()
                       : text + ": expected BEGIN-END in " + of_what + ", BEGIN < END";
        },
        "");
}

}  // namespace tfwarp
