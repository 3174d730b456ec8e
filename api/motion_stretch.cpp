#include <string>

#include "facade.hpp"
#include "motion_clip_impl.hpp"
#include "tfwarp/motion.hpp"
#include "warp/motion_stretcher.hpp"
#include "warp/stretch_limits.hpp"

namespace tfwarp {
namespace {

warp::MotionStretchParams params_of(const MotionOptions& o) {
    warp::MotionStretchParams p;
    p.root = o.root == RootMode::Travel ? warp::RootMode::Travel : warp::RootMode::InPlace;
    p.feet = o.feet == FeetMode::Lock ? warp::FeetMode::Lock : warp::FeetMode::Free;
    p.window = o.window;
    p.threads = o.threads > 0 ? o.threads : 1;
    return p;
}

const av::MotionClip& clip_of(const Motion& input) {
    const av::MotionClip& clip = input.impl().clip;
    if (clip.raw.frames() == 0) throw Error("the motion has no frames");
    return clip;
}

// The input's layout with new frames.
Motion motion_like(const av::MotionClip& like, warp::Track raw) {
    auto impl = std::make_unique<Motion::Impl>();
    impl->clip.format = like.format;
    impl->clip.bvh = like.bvh;
    impl->clip.csv = like.csv;
    impl->clip.skeleton = like.skeleton;
    impl->clip.decimals = like.decimals;
    impl->clip.raw = std::move(raw);
    return Motion(std::move(impl));
}

}  // namespace

Motion stretch_motion(const Motion& input, const StretchTarget& target, const MotionOptions& options) {
    return translate_errors([&] {
        const warp::StretchRequestSpec spec = spec_of(target, options.window);
        warp::check_stretch_request(spec);
        const av::MotionClip& clip = clip_of(input);
        warp::MotionStretcher stretcher(clip.skeleton, clip.raw, params_of(options));
        const warp::StretchTarget resolved =
            warp::resolve_stretch_request(spec, stretcher.input_frames(), stretcher.rate(),
                                          warp::kMotionMinRatio, warp::kMotionMaxRatio, "motion");
        warp::check_motion_window(static_cast<long long>(options.window), stretcher.input_frames());
        warp::MotionStretchResult s = options.method == MotionMethod::Resample
                                          ? stretcher.resample(resolved.map, resolved.output_frames)
                                          : stretcher.stretch(resolved.map, resolved.output_frames);
        return motion_like(clip, std::move(s.raw));
    });
}

Motion loop_motion(const Motion& input, std::size_t cycles, const MotionOptions& options) {
    return translate_errors([&] {
        if (cycles < 1) throw Error("--cycles " + std::to_string(cycles) + " must be at least 1");
        const av::MotionClip& clip = clip_of(input);
        warp::MotionStretcher stretcher(clip.skeleton, clip.raw, params_of(options));
        warp::check_motion_window(static_cast<long long>(options.window), stretcher.input_frames());
        warp::MotionLoopResult loop = stretcher.loop(cycles);
        return motion_like(clip, std::move(loop.raw));
    });
}

}  // namespace tfwarp
