#pragma once
// `stretch`'s --factor / --duration / --length / --timemap as the engine's stretch request
// (warp/stretch_target.hpp), the time map read from its file; shared by the audio and motion
// paths.
#include <cstddef>
#include <string>

#include "commands.hpp"
#include "warp/stretch_target.hpp"

namespace tfwarp {

using warp::StretchTarget;

// The request as the engine takes it, the time map read from its file.
warp::StretchRequestSpec stretch_spec(const StretchRequest& request);

// Throws unless exactly one of --factor, --duration, --length, --timemap is given (--duration
// may accompany --timemap) and each given value is finite and positive. Call it before reading
// the input, so argument errors come first.
void check_stretch_options(const StretchRequest& request);

// The map and output length for an input of `input_frames` at `rate` (warp::resolve_stretch_request).
StretchTarget resolve_stretch_target(const StretchRequest& request, std::size_t input_frames, double rate,
                                     double min_ratio, double max_ratio, const std::string& kind);

// Short, exact-enough rendering of a number for messages (%g with up to 6 digits).
inline std::string format_number(double value) { return warp::format_number(value); }

}  // namespace tfwarp
