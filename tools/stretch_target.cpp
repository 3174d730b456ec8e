#include "stretch_target.hpp"

#include <cmath>
#include <cstdio>

#include "av/error.hpp"
#include "av/time_map_csv.hpp"

namespace tfwarp {

std::string format_number(double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", value);
    return buf;
}

namespace {

std::string range_text(double lo, double hi) { return format_number(lo) + " .. " + format_number(hi); }

}  // namespace

void check_stretch_options(const StretchRequest& r) {
    const int given =
        (r.factor ? 1 : 0) + (r.length ? 1 : 0) + (r.timemap ? 1 : 0) + (r.duration && !r.timemap ? 1 : 0);
    if (given != 1)
        throw av::Error(
            "give exactly one of --factor, --duration, --length, --timemap (--duration may "
            "accompany --timemap)");
    if (r.factor && !(std::isfinite(*r.factor) && *r.factor > 0))
        throw av::Error("--factor " + format_number(*r.factor) + " must be a finite number > 0");
    if (r.duration && !(std::isfinite(*r.duration) && *r.duration > 0))
        throw av::Error("--duration " + format_number(*r.duration) +
                        " must be a finite number of seconds > 0");
    if (r.length && *r.length <= 0)
        throw av::Error("--length " + std::to_string(*r.length) + " must be a number of frames > 0");
    if (r.window < 0) throw av::Error("--window " + std::to_string(r.window) + " must be >= 0");
}

StretchTarget resolve_stretch_target(const StretchRequest& r, std::size_t input_frames, double rate,
                                     double min_ratio, double max_ratio, const std::string& kind) {
    check_stretch_options(r);
    const double input_seconds = static_cast<double>(input_frames) / rate;
    const std::string supported =
        "the supported range for " + kind + " is " + range_text(min_ratio, max_ratio);

    if (r.factor && !(*r.factor >= min_ratio && *r.factor <= max_ratio))
        throw av::Error("--factor " + format_number(*r.factor) + " is out of range: " + supported);

    warp::TimeMap map =
        r.factor    ? warp::TimeMap::from_factor(*r.factor, input_seconds)
        : r.length  ? warp::TimeMap::from_durations(input_seconds, static_cast<double>(*r.length) / rate)
        : r.timemap ? av::read_time_map(*r.timemap, input_seconds, r.duration ? *r.duration : 0.0)
                    : warp::TimeMap::from_durations(input_seconds, *r.duration);

    const double wanted = r.length ? static_cast<double>(*r.length) : std::round(map.output_seconds() * rate);
    if (!(wanted >= 1.0) || !std::isfinite(wanted))
        throw av::Error("the requested output is shorter than one frame");
    const auto output_frames = static_cast<std::size_t>(wanted);

    // One frame of slack: rounding a valid request to whole frames must not make it invalid.
    const double ratio = static_cast<double>(output_frames) / static_cast<double>(input_frames);
    const double in = static_cast<double>(input_frames);
    if (!(wanted + 1.0 >= min_ratio * in && wanted - 1.0 <= max_ratio * in))
        throw av::Error("the requested output (" + std::to_string(output_frames) + " frames) is " +
                        format_number(ratio) + " times the input (" + std::to_string(input_frames) +
                        " frames); " + supported);
    if (r.timemap && !(map.min_rate() >= min_ratio && map.max_rate() <= max_ratio))
        throw av::Error(*r.timemap + ": local rates " + format_number(map.min_rate()) + " .. " +
                        format_number(map.max_rate()) + " are out of range: " + supported);
    return StretchTarget{map, output_frames};
}

}  // namespace tfwarp
