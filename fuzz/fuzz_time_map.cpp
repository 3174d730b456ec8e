// Time map files on arbitrary bytes: the CSV and JSON parsers either throw av::Error or give
// finite points; warp::TimeMap::from_points either throws warp::Error or gives a monotone map
// whose lookups stay finite and inside its ends, and whose text round-trips.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "av/error.hpp"
#include "av/time_map_file.hpp"
#include "warp/error.hpp"
#include "warp/time_map.hpp"

namespace {

void require(bool ok) {
    if (!ok) __builtin_trap();
}

void check_map(const warp::TimeMap& map) {
    const auto& p = map.points();
    require(!p.empty());
    for (std::size_t i = 1; i < p.size(); ++i)
        require(p[i].input_seconds > p[i - 1].input_seconds && p[i].output_seconds > p[i - 1].output_seconds);
    const double in_end = map.input_seconds(), out_end = map.output_seconds();
    require(std::isfinite(in_end) && std::isfinite(out_end));
    // A steep segment may overflow the rate to +inf (e.g. "93E-323,39": 39 s of output from
    // 1e-322 s of input); callers compare the rates with their range, so only NaN would slip
    // through those checks.
    require(map.min_rate() >= 0.0 && map.max_rate() >= map.min_rate());
    for (int k = 0; k <= 8; ++k) {
        const double out = map.output_of_input(in_end * k / 8.0);
        const double in = map.input_of_output(out_end * k / 8.0);
        require(std::isfinite(out) && out >= 0.0 && out <= out_end);
        require(std::isfinite(in) && in >= 0.0 && in <= in_end);
    }
    // What the writers print reads back to the same points.
    const auto again = av::parse_time_points_csv(av::time_map_to_csv(map), "again.csv");
    require(again.size() == p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        require(again[i].input_seconds == p[i].input_seconds &&
                again[i].output_seconds == p[i].output_seconds);
    require(av::parse_time_points_json(av::time_map_to_json(map), "again.json").size() == p.size());
}

void try_points(const std::vector<warp::TimePoint>& points) {
    for (const auto& p : points) require(std::isfinite(p.input_seconds) && std::isfinite(p.output_seconds));
    // The input's duration: the last pair's, a little past it, and one that cuts it short.
    const double last = points.back().input_seconds;
    for (const double input_seconds : {last, last + 1.0, last * 0.5}) {
        for (const double output_seconds : {0.0, 2.5}) {
            try {
                check_map(warp::TimeMap::from_points(points, input_seconds, output_seconds));
            } catch (const warp::Error&) {}
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        try_points(av::parse_time_points_csv(text, "fuzz.csv"));
    } catch (const av::Error&) {}
    try {
        try_points(av::parse_time_points_json(text, "fuzz.json"));
    } catch (const av::Error&) {}
    return 0;
}
