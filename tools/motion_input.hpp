#pragma once
// A motion file read for the motion commands: the stream (what the writer needs) and the
// warp::MotionStretcher holding its channels, from the commands' motion options.
#include <cstddef>
#include <memory>
#include <string>

#include "av/motion_clip.hpp"
#include "warp/motion_stretcher.hpp"

namespace tfwarp {

struct LoadedMotion {
    av::MotionClip stream;  // its raw channels moved into the stretcher
    std::unique_ptr<warp::MotionStretcher> stretcher;
    unsigned threads = 1;
    double read_ms = 0;  // for the report's timing
};

struct MotionOptions {
    std::string root = "travel", groups, feet = "lock";
    unsigned threads = 0;
    long long window = 0;  // checked by check_window once the input's length is known
};

// Reads `path` (warnings to stderr) and converts it to curves on threads_or_default(threads)
// threads, for the per-joint conversions and the BVH text both ways. Throws av::Error.
LoadedMotion load_motion(const std::string& path, const MotionOptions& options);

// Throws av::Error unless OUT names the input's motion format (.bvh for .bvh, .csv for .csv).
void check_motion_output(const std::string& input, const std::string& output);

// Throws av::Error unless window is 0 or 4 .. frames.
void check_window(long long window, std::size_t frames);

}  // namespace tfwarp
