// tfwarp info IN: duration, rate, channels and format of a file.
#include <cstdio>
#include <memory>

#include "av/audio_input.hpp"
#include "commands.hpp"
#include "film_commands.hpp"
#include "motion_commands.hpp"
#include "report_json.hpp"
#include "reports.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"

namespace tfwarp {
namespace {

int run_info_audio(const InfoRequest& request) {
    const av::AudioInfo info = av::probe_audio_any(request.input, request.stream);
    if (request.json) {
        AudioInfoReport report;
        report.input = request.input;
        report.duration_seconds = info.seconds;
        report.frames = info.frames;
        report.rate = info.rate;
        report.channels = info.channels;
        report.format = info.format_name;
        std::fputs(report_json(report).c_str(), stdout);
    } else {
        std::printf("%s: audio, %.3f s, %zu frames, %s Hz, %zu channel%s, %s\n", request.input.c_str(),
                    info.seconds, info.frames, format_number(info.rate).c_str(), info.channels,
                    info.channels == 1 ? "" : "s", info.format_name.c_str());
    }
    return 0;
}

}  // namespace

RunCommand add_info_command(CLI::App& app) {
    auto req = std::make_shared<InfoRequest>();
    auto* cmd =
        app.add_subcommand("info", "Print duration, rate, channels and format of IN (a film: every stream)");
    cmd->add_option("IN", req->input, "input file")->required();
    cmd->add_flag("--json", req->json, "print JSON");
    cmd->add_option("--stream", req->stream,
                    "audio: stream N of the input container (as ffprobe numbers them)")
        ->type_name("N");
    return [req]() {
        if (is_motion_path(req->input)) return run_info_motion(*req);
        if (req->stream < 0 && has_picture(req->input)) return run_info_film(*req);
        return run_info_audio(*req);
    };
}

}  // namespace tfwarp
