// tfwarp cycle IN: the fundamental cycle of a stream and how sure the detector is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "audio_file_warp.hpp"
#include "av/error.hpp"
#include "commands.hpp"
#include "mono_excerpt.hpp"
#include "motion_commands.hpp"
#include "option_checks.hpp"
#include "report_json.hpp"
#include "reports.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "warp/audio_cycle.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

int run_cycle_audio(const CycleRequest& request) {
    warp::AudioCycleSearch params;
    params.min_seconds = request.min_seconds.value_or(params.min_seconds);
    params.max_seconds = request.max_seconds.value_or(params.max_seconds);
    warp::check_audio_cycle_search(params);

    const MonoExcerpt excerpt = read_mono_excerpt(request.input, request.stream, warp::kMaxCycleFrames);
    const std::vector<float>& mono = excerpt.mono;
    const double rate = excerpt.rate;
    const warp::AudioCycle found = warp::find_mix_cycle(mono, rate, params);
    const warp::Cycle& cycle = found.cycle;
    const std::optional<warp::Cycle>& beyond = found.beyond;
    const bool excerpted = excerpt.excerpted();
    if (excerpted)
        std::fprintf(stderr, "tfwarp: note: %s: the cycle is found in its first %.1f s (of %.1f s)\n",
                     request.input.c_str(), mono.size() / rate, excerpt.total_frames / rate);

    if (request.json) {
        AudioCycleReport report;
        report.input = request.input;
        report.found = cycle.found;
        report.cycle_samples = cycle.frames;
        report.cycle_seconds = cycle.seconds;
        report.confidence = cycle.confidence;
        report.rate = rate;
        if (excerpted) report.analysed_seconds = mono.size() / rate;
        report.search_seconds = {params.min_seconds, params.max_seconds};
        if (beyond) report.beyond_seconds = beyond->seconds, report.beyond_confidence = beyond->confidence;
        std::fputs(report_json(report).c_str(), stdout);
    } else if (cycle.found) {
        std::printf("%s: cycle %.2f samples (%.3f ms, %.1f Hz), confidence %.2f\n", request.input.c_str(),
                    cycle.frames, cycle.seconds * 1000.0, 1.0 / cycle.seconds, cycle.confidence);
    } else if (beyond) {
        std::printf(
            "%s: no clear cycle in %s .. %s ms; the strongest repetition is at %.3f ms (%.2f samples, "
            "confidence %.2f): use --max-seconds\n",
            request.input.c_str(), format_number(1000 * params.min_seconds).c_str(),
            format_number(1000 * params.max_seconds).c_str(), 1000 * beyond->seconds, beyond->frames,
            beyond->confidence);
    } else {
        std::printf("%s: no clear cycle between %s and %s s (best confidence %.2f)\n", request.input.c_str(),
                    format_number(params.min_seconds).c_str(), format_number(params.max_seconds).c_str(),
                    cycle.confidence);
    }
    return 0;
}

}  // namespace

RunCommand add_cycle_command(CLI::App& app) {
    auto req = std::make_shared<CycleRequest>();
    const CLI::Validator seconds = finite_number({0.0, kInfinity, true, "a positive number of seconds"});
    auto* cmd = app.add_subcommand("cycle", "Detect the fundamental cycle (period) of IN");
    cmd->add_option("IN", req->input, "input file")->required();
    cmd->add_flag("--json", req->json, "print JSON: found, cycle_samples, cycle_seconds, confidence");
    cmd->add_option("--stream", req->stream,
                    "audio: stream N of the input container (as ffprobe numbers them)")
        ->type_name("N");
    cmd->add_option("--min-seconds", req->min_seconds, "shortest cycle searched (audio: 0.002)")
        ->check(seconds);
    cmd->add_option("--max-seconds", req->max_seconds, "longest cycle searched (audio: 0.05)")
        ->check(seconds);
    add_threads_option(cmd, req->threads);
    return [req]() {
        if (is_motion_path(req->input)) return run_cycle_motion(*req);
        return run_cycle_audio(*req);
    };
}

}  // namespace tfwarp
