#include "tfwarp/cycle.hpp"

#include "facade.hpp"
#include "motion_clip_impl.hpp"
#include "warp/channel_mix.hpp"
#include "warp/cycle.hpp"
#include "warp/motion_stretcher.hpp"

namespace tfwarp {
namespace {

// The command's default search ranges: audio a pitch period (20 .. 500 Hz), motion a gait cycle.
constexpr double kAudioMinSeconds = 0.002, kAudioMaxSeconds = 0.05;
constexpr double kMotionMinSeconds = 0.25, kMotionMaxSeconds = 2.5;

}  // namespace

Cycle find_cycle(const Audio& input, const CycleSearch& search) {
    return translate_errors([&] {
        warp::CycleParams params;
        params.min_seconds = search.min_seconds > 0 ? search.min_seconds : kAudioMinSeconds;
        params.max_seconds = search.max_seconds > 0 ? search.max_seconds : kAudioMaxSeconds;
        if (!(params.min_seconds < params.max_seconds))
            throw Error("the search range --min-seconds " + warp::format_number(params.min_seconds) +
                        " .. --max-seconds " + warp::format_number(params.max_seconds) +
                        " must be increasing");
        const warp::Track track = track_of(input);
        // The cycle of the mix: one period for all channels, as one partition serves them all.
        const std::vector<float> mono = warp::mono_mix(track);
        const warp::Cycle c = warp::detect_cycle(mono.data(), mono.size(), track.rate, params);
        return Cycle{c.found, c.frames, c.seconds, c.confidence};
    });
}

MotionCycle find_motion_cycle(const Motion& input, const CycleSearch& search, unsigned threads) {
    return translate_errors([&] {
        const av::MotionClip& clip = input.impl().clip;
        if (clip.raw.frames() == 0) throw Error("the motion has no frames");
        warp::MotionCycleSearch s;
        s.min_seconds = search.min_seconds > 0 ? search.min_seconds : kMotionMinSeconds;
        s.max_seconds = search.max_seconds > 0 ? search.max_seconds : kMotionMaxSeconds;
        if (!(s.min_seconds < s.max_seconds)) throw Error("the search range must be positive and increasing");
        warp::MotionStretchParams params;
        params.threads = threads > 0 ? threads : 1;
        const warp::MotionStretcher stretcher(clip.skeleton, clip.raw, params);
        const warp::MotionCycles found = stretcher.find_cycles(s);
        MotionCycle out;
        for (const warp::GroupCycleSummary& g : found.groups) {
            out.groups.push_back({g.name, Cycle{g.found, g.frames, g.seconds, g.confidence}});
            if (g.name == found.cycle.driving_group) out.cycle.confidence = g.confidence;
        }
        out.cycle.found = found.cycle.cycle_found;
        out.cycle.frames = found.cycle.cycle_found ? found.cycle.cycle_frames : 0.0;
        out.cycle.seconds = out.cycle.frames / stretcher.rate();
        out.driving_group = found.cycle.driving_group;
        return out;
    });
}

}  // namespace tfwarp
