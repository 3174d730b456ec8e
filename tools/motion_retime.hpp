#pragma once
// Retiming a motion or parameter track by a time map, by resampling (for `align
// --retime-motion` and `sync --method resample`): output frame k, at time k / fps on the new
// timeline, shows the input at map(k / fps). For lip-sync this is what is wanted: a mouth-open
// curve must follow every syllable of the new take, not repeat whole cycles.
//
// BVH rotations are never interpolated as Euler angles: the motion goes through
// warp::motion_to_curves (rotation vectors, root velocities), the curves are sampled, rate
// curves scaled by the local rate, and converted back.
#include <cstddef>
#include <string>

#include "warp/time_map.hpp"

namespace tfwarp {

struct RetimeResult {
    std::size_t input_frames = 0, output_frames = 0;
    double rate = 0.0;  // frames per second
    double input_seconds = 0.0, output_seconds = 0.0;
};

// `new_to_old` maps output time to input time; the output lasts new_to_old.input_seconds()
// (rounded to whole frames). Input and output are .bvh or .csv (the same kind).
RetimeResult retime_motion_file(const std::string& input, const std::string& output,
                                const warp::TimeMap& new_to_old);

// Duration and frame rate of a motion file without warping it.
RetimeResult probe_motion_file(const std::string& path);

}  // namespace tfwarp
