#pragma once
// The frame times a motion file may have. Outside them the file is taken as damaged or hostile:
// a frame time of a nanosecond turns seconds of motion into billions of frames for the
// per-second sizes of the engine (the feet's ramps, the cycle search), and one over ten seconds
// is no sampled motion.
#include <string>

namespace av {

constexpr double kMinFrameSeconds = 1e-5;  // 100,000 frames per second
constexpr double kMaxFrameSeconds = 10.0;

inline bool frame_seconds_in_range(double seconds) {
    return seconds >= kMinFrameSeconds && seconds <= kMaxFrameSeconds;
}

inline std::string frame_seconds_range_text() { return "0.00001 .. 10 s (100000 .. 0.1 frames per second)"; }

}  // namespace av
