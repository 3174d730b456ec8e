#pragma once
// How a request for an output length (a factor, a duration, a length in frames, or a time map)
// becomes one TimeMap and an exact output length, for every kind of stream.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

#include "warp/time_map.hpp"

namespace warp {

// Exactly one of factor, duration, length, time_map (duration may accompany time_map).
struct StretchRequestSpec {
    std::optional<double> factor;         // output duration = factor x input duration
    std::optional<double> duration;       // output seconds (alone, or with the time map)
    std::optional<long long> length;      // output frames
    std::optional<std::string> time_map;  // the time map's name (a file), read by read_time_map
    // Reads the time map named time_map for an input of input_seconds and the output_seconds
    // asked for (0: the map's own end). The engine reads no file: the caller does.
    std::function<TimeMap(const std::string& name, double input_seconds, double output_seconds)>
        read_time_map;
    long long window = 0;  // > 0: a fixed window of this many frames (checked >= 0 only)
};

struct StretchTarget {
    TimeMap map;
    std::size_t output_frames;
};

// Throws warp::Error unless exactly one of the request's targets is given and each given value
// is finite and positive. Call it before reading the input, so argument errors come first.
void check_stretch_request(const StretchRequestSpec& request);

// The map and output length for an input of `input_frames` at `rate`. Every ratio of output
// to input (the factor, the overall ratio, and each local rate of a time map) must lie in
// [min_ratio, max_ratio]; `kind` names the stream in the message ("audio", "motion"). Motion
// passes 0 and infinity (no ratio bound; its size is bounded by MotionStretcher).
StretchTarget resolve_stretch_request(const StretchRequestSpec& request, std::size_t input_frames,
                                      double rate, double min_ratio, double max_ratio,
                                      const std::string& kind);

// Short, exact-enough rendering of a number for messages (%g with up to 6 digits).
std::string format_number(double value);

}  // namespace warp
