#include "tfwarp/cycle.hpp"

#include "facade.hpp"
#include "motion_clip_impl.hpp"
#include "warp/audio_cycle.hpp"
#include "warp/motion_stretcher.hpp"

namespace tfwarp {
namespace {

Cycle cycle_of(const warp::Cycle& c) {
    Cycle out;
    out.found = c.found;
    out.frames = c.frames;
    out.seconds = c.seconds;
    out.confidence = c.confidence;
    return out;
}

}  // namespace

Cycle find_cycle(const Audio& input, const CycleSearch& search) {
    return translate_errors([&] {
        warp::AudioCycleSearch s;
        if (search.min_seconds > 0) s.min_seconds = search.min_seconds;
        if (search.max_seconds > 0) s.max_seconds = search.max_seconds;
        const warp::AudioCycle found = warp::find_audio_cycle(track_of(input), s);
        const warp::Cycle& c = found.cycle;
        Cycle out = cycle_of(c);
        if (found.beyond)
            out.beyond_seconds = found.beyond->seconds, out.beyond_confidence = found.beyond->confidence;
        return out;
    });
}

MotionCycle find_motion_cycle(const Motion& input, const CycleSearch& search, unsigned threads) {
    return translate_errors([&] {
        const av::MotionClip& clip = input.impl().clip;
        if (clip.raw.frames() == 0) throw Error("the motion has no frames");
        warp::MotionCycleSearch s;
        if (search.min_seconds > 0) s.min_seconds = search.min_seconds;
        if (search.max_seconds > 0) s.max_seconds = search.max_seconds;
        warp::check_motion_cycle_search(s);
        warp::MotionStretchParams params;
        params.threads = threads > 0 ? threads : 1;
        const warp::MotionStretcher stretcher(clip.skeleton, clip.raw, params);
        const warp::MotionCycles found = stretcher.find_cycles(s);
        MotionCycle out;
        for (const warp::GroupCycleSummary& g : found.groups) {
            out.groups.push_back(
                {g.name, cycle_of(warp::Cycle{g.found, g.frames, g.seconds, g.confidence, false})});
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
