#include "motion_retime.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "av/error.hpp"
#include "av/motion_clip.hpp"
#include "av/path_extension.hpp"
#include "warp/motion_stretcher.hpp"

namespace tfwarp {

namespace {

bool is_bvh(const std::string& path) { return av::lowercase_extension(path) == "bvh"; }

std::size_t output_frames_for(const warp::TimeMap& new_to_old, double rate) {
    const auto n = static_cast<std::size_t>(std::lround(new_to_old.input_seconds() * rate));
    return std::max<std::size_t>(n, 1);
}

}  // namespace

RetimeResult probe_motion_file(const std::string& path) {
    const av::MotionClip m = av::read_motion(path);
    RetimeResult r;
    r.input_frames = m.raw.frames();
    r.rate = m.raw.rate;
    if (r.input_frames == 0) throw av::Error(path + ": the motion has no frames");
    r.input_seconds = static_cast<double>(r.input_frames) / r.rate;
    return r;
}

RetimeResult retime_motion_file(const std::string& input, const std::string& output,
                                const warp::TimeMap& new_to_old) {
    if (is_bvh(input) != is_bvh(output))
        throw av::Error(output + ": the retimed motion must be written in the input's format (" +
                        (is_bvh(input) ? std::string(".bvh") : std::string(".csv")) + ")");
    av::MotionClip m = av::read_motion(input);
    RetimeResult r;
    r.input_frames = m.raw.frames();
    r.rate = m.raw.rate;
    if (r.input_frames == 0) throw av::Error(input + ": the motion has no frames");
    r.output_frames = output_frames_for(new_to_old, r.rate);
    // The engine's plain resampling: output time to input time is new_to_old, read the other
    // way round.
    warp::MotionStretcher stretcher(m.skeleton, std::move(m.raw));
    const warp::MotionStretchResult s = stretcher.resample(new_to_old.inverse(), r.output_frames);
    av::write_motion(output, m, s.raw);
    r.input_seconds = static_cast<double>(r.input_frames) / r.rate;
    r.output_seconds = static_cast<double>(r.output_frames) / r.rate;
    return r;
}

}  // namespace tfwarp
