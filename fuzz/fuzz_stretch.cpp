// The whole audio stretch path on arbitrary bytes read as an audio file in memory: a file either
// fails to read with av::Error, or analyse -> plan -> apply gives exactly the requested number
// of frames in every channel, all finite. The factor comes from the first byte, in [0.25, 4].
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "av/audio_file.hpp"
#include "av/error.hpp"
#include "core/warp.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/error.hpp"
#include "warp/planner.hpp"
#include "warp/time_map.hpp"

namespace {

// One execution must stay fast: longer inputs are cut to this many frames.
constexpr std::size_t kMaxFrames = std::size_t{1} << 16;

void require(bool ok) {
    if (!ok) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    // 0 -> 0.25, 255 -> 4, spaced evenly in log2.
    const double factor = std::exp2(-2.0 + 4.0 * data[0] / 255.0);
    av::AudioFile file;
    try {
        file = av::read_audio_memory(data + 1, size - 1, "fuzz.wav");
    } catch (const av::Error&) {
        return 0;
    }
    warp::Track& track = file.track;
    require(track.channel_count() >= 1 && track.frames() >= 1 && track.rate > 0);
    for (const auto& c : track.channels) require(c.size() == track.frames());
    if (track.channel_count() > 8) return 0;  // libsndfile allows 1024; keep one run small
    // Float files can hold NaN and inf: the engine must not crash on them, but finite output
    // is only promised for finite input.
    bool finite_input = true;
    for (auto& c : track.channels) {
        if (c.size() > kMaxFrames) c.resize(kMaxFrames);
        for (float x : c) finite_input = finite_input && std::isfinite(x);
    }

    const std::size_t n = track.frames();
    const auto out_frames = static_cast<std::size_t>(std::llround(factor * static_cast<double>(n)));
    if (out_frames < 1) return 0;
    const warp::TimeMap map = warp::TimeMap::from_factor(factor, track.seconds());
    // Both window modes, the fixed one with a length taken from the second byte.
    for (const std::size_t fixed : {std::size_t{0}, std::size_t{2} + data[1] * 8}) {
        if (fixed > n) continue;
        warp::AudioAnalysisParams params;
        params.fixed_window = fixed;
        const warp::AudioAnalysis analysis = warp::analyse_audio(track, params);
        // A request the windows cannot meet (a few samples squeezed to fewer) is a documented
        // warp::Error, which the tools report as a one-line error.
        warp::Plan plan;
        try {
            plan = warp::plan_warp(analysis.partition, analysis.cost, map, track.rate, out_frames,
                                   analysis.planner);
        } catch (const warp::Error&) {
            continue;
        }
        const warp::Track out = warp::apply_plan(track, plan);
        require(out.channel_count() == track.channel_count());
        for (const auto& c : out.channels) {
            require(c.size() == out_frames);
            if (finite_input)
                for (float x : c) require(std::isfinite(x));
        }
    }
    return 0;
}
