#include "warp/stretch_target.hpp"

#include <cmath>
#include <cstdio>

#include "warp/error.hpp"

namespace warp {

std::string format_number(double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", value);
    return buf;
}

namespace {

std::string range_text(double lo, double hi) { return format_number(lo) + " .. " + format_number(hi); }

}  // namespace

void check_stretch_request(const StretchRequestSpec& r) {
    const int given =
        (r.factor ? 1 : 0) + (r.length ? 1 : 0) + (r.time_map ? 1 : 0) + (r.duration && !r.time_map ? 1 : 0);
    if (given != 1)
        throw Error(
            "give exactly one of --factor, --duration, --length, --timemap (--duration may "
            "accompany --timemap)");
    if (r.factor && !(std::isfinite(*r.factor) && *r.factor > 0))
        throw Error("--factor " + format_number(*r.factor) + " must be a finite number > 0");
    if (r.duration && !(std::isfinite(*r.duration) && *r.duration > 0))
        throw Error("--duration " + format_number(*r.duration) + " must be a finite number of seconds > 0");
    if (r.length && *r.length <= 0)
        throw Error("--length " + std::to_string(*r.length) + " must be a number of frames > 0");
    if (r.window < 0) throw Error("--window " + std::to_string(r.window) + " must be >= 0");
}

StretchTarget resolve_stretch_request(const StretchRequestSpec& r, std::size_t input_frames, double rate,
                                      double min_ratio, double max_ratio, const std::string& kind) {
    check_stretch_request(r);
    const double input_seconds = static_cast<double>(input_frames) / rate;
    const std::string supported =
        "the supported range for " + kind + " is " + range_text(min_ratio, max_ratio);

    if (r.factor && !(*r.factor >= min_ratio && *r.factor <= max_ratio))
        throw Error("--factor " + format_number(*r.factor) + " is out of range: " + supported);

    TimeMap map = r.factor     ? TimeMap::from_factor(*r.factor, input_seconds)
                  : r.length   ? TimeMap::from_durations(input_seconds, static_cast<double>(*r.length) / rate)
                  : r.time_map ? r.read_time_map(*r.time_map, input_seconds, r.duration ? *r.duration : 0.0)
                               : TimeMap::from_durations(input_seconds, *r.duration);

    const double wanted = r.length ? static_cast<double>(*r.length) : std::round(map.output_seconds() * rate);
    if (!(wanted >= 1.0) || !std::isfinite(wanted))
        throw Error("the requested output is shorter than one frame");
    // Without a ratio bound (motion) a factor can ask for more frames than a size_t holds.
    if (!(wanted <= 1e15))
        throw Error("the requested output (" + format_number(wanted) + " frames) is too long to make");
    const auto output_frames = static_cast<std::size_t>(wanted);

    // One frame of slack: rounding a valid request to whole frames must not make it invalid.
    const double ratio = static_cast<double>(output_frames) / static_cast<double>(input_frames);
    const double in = static_cast<double>(input_frames);
    if (!(wanted + 1.0 >= min_ratio * in && wanted - 1.0 <= max_ratio * in))
        throw Error("the requested output (" + std::to_string(output_frames) + " frames) is " +
                    format_number(ratio) + " times the input (" + std::to_string(input_frames) +
                    " frames); " + supported);
    if (r.time_map && !(map.min_rate() >= min_ratio && map.max_rate() <= max_ratio))
        throw Error(*r.time_map + ": local rates " + format_number(map.min_rate()) + " .. " +
                    format_number(map.max_rate()) + " are out of range: " + supported);
    return StretchTarget{map, output_frames};
}

}  // namespace warp
