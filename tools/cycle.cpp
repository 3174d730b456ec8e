// tfwarp cycle IN: the fundamental cycle of a stream and how sure the detector is.
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "commands.hpp"
#include "motion_commands.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "warp/cycle.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

// Audio: a pitch period, 20 Hz .. 500 Hz.
constexpr double kAudioMinSeconds = 0.002, kAudioMaxSeconds = 0.05;

int run_cycle_audio(const CycleRequest& r) {
    warp::CycleParams params;
    params.min_seconds = r.min_seconds.value_or(kAudioMinSeconds);
    params.max_seconds = r.max_seconds.value_or(kAudioMaxSeconds);
    if (!(std::isfinite(params.min_seconds) && std::isfinite(params.max_seconds) && params.min_seconds > 0 &&
          params.min_seconds < params.max_seconds))
        throw av::Error("the search range --min-seconds " + format_number(params.min_seconds) +
                        " .. --max-seconds " + format_number(params.max_seconds) +
                        " must be positive and increasing");

    const av::AudioInput in = av::read_audio_any(r.input, r.stream);
    const warp::Track& track = in.track;
    // The cycle of the mix: one period for all channels, as one partition serves them all.
    std::vector<float> mono(track.frames(), 0.0f);
    const float scale = 1.0f / static_cast<float>(track.channel_count());
    for (const auto& channel : track.channels)
        for (std::size_t i = 0; i < mono.size(); ++i) mono[i] += channel[i] * scale;
    const warp::Cycle cycle = warp::detect_cycle(mono.data(), mono.size(), track.rate, params);

    if (r.json) {
        nlohmann::json out;
        out["input"] = r.input;
        out["found"] = cycle.found;
        out["cycle_samples"] = cycle.frames;
        out["cycle_seconds"] = cycle.seconds;
        out["confidence"] = cycle.confidence;
        out["rate"] = track.rate;
        out["search_seconds"] = {params.min_seconds, params.max_seconds};
        std::printf("%s\n", out.dump(2).c_str());
    } else if (cycle.found) {
        std::printf("%s: cycle %.2f samples (%.3f ms, %.1f Hz), confidence %.2f\n", r.input.c_str(),
                    cycle.frames, cycle.seconds * 1000.0, 1.0 / cycle.seconds, cycle.confidence);
    } else {
        std::printf("%s: no clear cycle between %s and %s s (best confidence %.2f)\n", r.input.c_str(),
                    format_number(params.min_seconds).c_str(), format_number(params.max_seconds).c_str(),
                    cycle.confidence);
    }
    return 0;
}

}  // namespace

RunCommand add_cycle_command(CLI::App& app) {
    auto req = std::make_shared<CycleRequest>();
    auto lo = std::make_shared<double>(0.0), hi = std::make_shared<double>(0.0);
    auto* cmd = app.add_subcommand("cycle", "Detect the fundamental cycle (period) of IN");
    cmd->add_option("IN", req->input, "input file")->required();
    cmd->add_flag("--json", req->json, "print JSON: found, cycle_samples, cycle_seconds, confidence");
    cmd->add_option("--stream", req->stream,
                    "audio: stream N of the input container (as ffprobe numbers them)")
        ->type_name("N");
    auto* min_opt = cmd->add_option("--min-seconds", *lo, "shortest cycle searched (audio: 0.002)");
    auto* max_opt = cmd->add_option("--max-seconds", *hi, "longest cycle searched (audio: 0.05)");
    add_threads_option(cmd, req->threads);
    return [req, lo, hi, min_opt, max_opt]() {
        CycleRequest r = *req;
        if (min_opt->count()) r.min_seconds = *lo;
        if (max_opt->count()) r.max_seconds = *hi;
        if (is_motion_path(r.input)) return run_cycle_motion(r);
        return run_cycle_audio(r);
    };
}

}  // namespace tfwarp
