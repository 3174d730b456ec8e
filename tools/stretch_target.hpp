#pragma once
// How `stretch` turns --factor / --duration / --length / --timemap into one TimeMap and an
// exact output length, shared by the audio and motion paths.
#include <cstddef>
#include <string>

#include "commands.hpp"
#include "warp/time_map.hpp"

namespace tfwarp {

struct StretchTarget {
    warp::TimeMap map;
    std::size_t output_frames;
};

// Throws av::Error unless exactly one of --factor, --duration, --length, --timemap is given
// (--duration may accompany --timemap) and each given value is finite and positive. Call it
// before reading the input, so argument errors come first.
void check_stretch_options(const StretchRequest& request);

// The map and output length for an input of `input_frames` at `rate`. Every ratio of output
// to input (the factor, the overall ratio, and each local rate of a time map) must lie in
// [min_ratio, max_ratio]; `kind` names the stream in the message ("audio", "motion").
StretchTarget resolve_stretch_target(const StretchRequest& request, std::size_t input_frames, double rate,
                                     double min_ratio, double max_ratio, const std::string& kind);

// Short, exact-enough rendering of a number for messages (%g with up to 6 digits).
std::string format_number(double value);

}  // namespace tfwarp
