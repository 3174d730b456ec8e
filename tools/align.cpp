// tfwarp align GUIDE DUB OUT: DUB warped so that its timing follows GUIDE (design §7).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "audio_file_warp.hpp"
#include "av/atomic_file.hpp"
#include "av/audio_file.hpp"
#include "av/error.hpp"
#include "av/text_file.hpp"
#include "av/time_map_csv.hpp"
#include "motion_retime.hpp"
#include "stopwatch.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "sync_commands.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/dtw.hpp"
#include "warp/features.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

// Where a segment's alignment is called poor in the report and on stderr.
constexpr double kSegmentMinConfidence = 0.5;
constexpr double kSegmentMaxResidualMs = 45.0;  // ITU-R BT.1359: early sound detectable beyond
constexpr double kMinSpeechFraction = 0.2;

std::vector<warp::TimeRange> parse_protect(const std::vector<std::string>& specs) {
    std::vector<warp::TimeRange> out;
    for (const std::string& s : specs) {
        const auto dash = s.find('-', 1);
        char* end = nullptr;
        warp::TimeRange r;
        bool ok = dash != std::string::npos;
        if (ok) {
            const std::string a = s.substr(0, dash), b = s.substr(dash + 1);
            r.begin_seconds = std::strtod(a.c_str(), &end);
            ok = end != a.c_str() && *end == '\0';
            r.end_seconds = std::strtod(b.c_str(), &end);
            ok = ok && end != b.c_str() && *end == '\0';
        }
        if (!ok || !(r.end_seconds > r.begin_seconds) || r.begin_seconds < 0)
            throw av::Error("--protect " + s + ": expected BEGIN-END in seconds of the dub, BEGIN < END");
        out.push_back(r);
    }
    return out;
}

void check_request(const AlignRequest& r) {
    if (!(r.max_shift > 0) || !std::isfinite(r.max_shift))
        throw av::Error("--max-shift " + format_number(r.max_shift) +
                        " must be a positive number of seconds");
    if (!(r.max_rate > 1.0 && r.max_rate <= 4.0))
        throw av::Error("--max-rate " + format_number(r.max_rate) + " must be greater than 1 and at most 4");
    if (!r.map_in.empty() && !r.protect.empty())
        throw av::Error("--protect applies to the alignment; it cannot change a map given with --map-in");
    av::check_output_path(r.dub, r.output);
    av::check_output_path(r.guide, r.output);
    for (const std::string* extra : {&r.report, &r.map_out}) {
        if (extra->empty()) continue;
        if (*extra == r.output) throw av::Error(*extra + ": would overwrite the output");
        av::check_output_path(r.dub, *extra);
    }
    if (!r.retime_motion.empty()) {
        if (r.retime_motion.size() != 2)
            throw av::Error("--retime-motion takes two files: IN.bvh|IN.csv OUT.bvh|OUT.csv");
        av::check_output_path(r.retime_motion[0], r.retime_motion[1]);
        // Read the motion now: a bad one must fail before any output is written.
        probe_motion_file(r.retime_motion[0]);
    }
}

double seconds_of(const av::AudioInfo& info) { return static_cast<double>(info.frames) / info.rate; }

nlohmann::json map_points_json(const warp::TimeMap& map) {
    nlohmann::json pts = nlohmann::json::array();
    for (const warp::TimePoint& p : map.points()) pts.push_back({p.input_seconds, p.output_seconds});
    return pts;
}

int run_align(const AlignRequest& r) {
    check_request(r);
    const std::vector<warp::TimeRange> protect = parse_protect(r.protect);
    Stopwatch clock;
    AudioFileInput guide = open_sync_input(r.guide, "guide");
    AudioFileInput dub = open_sync_input(r.dub, "dub");
    const double t_read = clock.lap_ms();
    const double guide_seconds = seconds_of(guide.info()), dub_seconds = seconds_of(dub.info());

    nlohmann::json report;
    report["guide"] = r.guide;
    report["dub"] = r.dub;
    report["output"] = r.output;
    report["guide_seconds"] = guide_seconds;
    report["dub_seconds"] = dub_seconds;
    report["guide_rate"] = guide.info().rate;
    report["dub_rate"] = dub.info().rate;

    warp::TimeMap map = warp::TimeMap::from_durations(dub_seconds, guide_seconds);
    double confidence = 1.0;
    std::vector<std::string> warnings;
    double t_features = 0, t_dtw = 0;
    if (!r.map_in.empty()) {
        map = av::read_time_map(r.map_in, dub_seconds);
        report["map_in"] = r.map_in;
        if (map.min_rate() < 0.25 || map.max_rate() > 4.0)
            throw av::Error(r.map_in + ": local rates " + format_number(map.min_rate()) + " .. " +
                            format_number(map.max_rate()) + " are out of range 0.25 .. 4 for audio");
    } else {
        const warp::FeatureFrames fg = stream_features(guide, "guide");
        const warp::FeatureFrames fd = stream_features(dub, "dub");
        t_features = clock.lap_ms();
        warp::DtwParams dp;
        dp.max_shift_seconds = r.max_shift;
        dp.max_rate = r.max_rate;
        dp.protect = protect;
        const warp::Alignment al = warp::align_features(fg, fd, guide_seconds, dub_seconds, dp);
        t_dtw = clock.lap_ms();
        map = al.map;
        confidence = al.confidence;
        report["confidence"] = confidence;
        nlohmann::json segs = nlohmann::json::array();
        for (const warp::AlignmentSegment& s : al.segments) {
            const bool speech = s.speech_fraction >= kMinSpeechFraction;
            const bool poor =
                speech && (s.confidence < kSegmentMinConfidence || s.residual_ms > kSegmentMaxResidualMs);
            segs.push_back({{"dub_begin", s.dub_begin},
                            {"dub_end", s.dub_end},
                            {"guide_begin", s.guide_begin},
                            {"guide_end", s.guide_end},
                            {"speech_fraction", s.speech_fraction},
                            {"confidence", s.confidence},
                            {"offset_ms", s.offset_ms},
                            {"residual_ms", s.residual_ms},
                            {"poor", poor}});
            if (poor) {
                char buf[256];
                std::snprintf(
                    buf, sizeof buf, "dub %.2f-%.2f s: %s (confidence %.2f, residual %.0f ms)", s.dub_begin,
                    s.dub_end,
                    s.confidence < kSegmentMinConfidence ? "weak match" : "the map could not follow the path",
                    s.confidence, s.residual_ms);
                warnings.push_back(buf);
            }
        }
        report["segments"] = segs;
        // The offset the map applies (guide - dub), every 0.1 s of the dub.
        nlohmann::json curve = nlohmann::json::array();
        for (double t = 0; t <= dub_seconds + 1e-9; t += 0.1)
            curve.push_back({t, 1000.0 * (map.output_of_input(t) - t)});
        report["offset_curve_ms"] = curve;
        report["max_shift_seconds"] = r.max_shift;
        report["max_rate"] = r.max_rate;
        nlohmann::json prot = nlohmann::json::array();
        for (const auto& p : protect) prot.push_back({p.begin_seconds, p.end_seconds});
        report["protect"] = prot;
    }
    report["map_points"] = map_points_json(map);
    report["warnings"] = warnings;

    const bool matched = confidence >= r.min_confidence;
    if (!matched && !r.force) {
        report["written"] = false;
        if (!r.report.empty()) av::write_text_file(r.report, report.dump(2) + "\n");
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "%s does not match %s: confidence %.2f (below %.2f); nothing written "
                      "(--force writes it anyway)",
                      r.dub.c_str(), r.guide.c_str(), confidence, r.min_confidence);
        throw av::Error(buf);
    }
    if (!matched) {
        char buf[128];
        std::snprintf(buf, sizeof buf,
                      "the dub does not match the guide (confidence %.2f); written because of --force",
                      confidence);
        warnings.push_back(buf);
    }

    // The dub read again block by block and warped as `stretch` does: a map is applied the same
    // streaming way whichever command computed it.
    const double rate = dub.info().rate;
    const auto output_frames = static_cast<std::size_t>(std::llround(map.output_seconds() * rate));
    AudioFileWarpParams params;
    params.threads = threads_or_default(r.threads);
    if (!r.map_in.empty()) params.before_commit = [&](float peak) { refuse_silence(r.dub, "dub", peak); };
    const AudioFileWarpResult done = warp_audio_file(
        dub, r.output, warp::OutputClock::from_map(map, rate, dub.info().frames, output_frames),
        output_frames, params);
    const double t_warp = clock.lap_ms() - done.write_ms;
    const warp::StretchStats& stats = done.stats;
    const av::AudioWriteResult& written = done.written;
    const double out_seconds = static_cast<double>(done.output_frames) / rate;
    if (!r.map_out.empty()) av::write_time_map(r.map_out, map);

    RetimeResult retimed;
    if (!r.retime_motion.empty()) {
        // The motion was made for the guide; it must now follow the dub: dub time -> guide time
        // is exactly "new time -> old time".
        retimed = retime_motion_file(r.retime_motion[0], r.retime_motion[1], map);
        report["retime_motion"] = {{"input", r.retime_motion[0]},
                                   {"output", r.retime_motion[1]},
                                   {"input_frames", retimed.input_frames},
                                   {"output_frames", retimed.output_frames},
                                   {"rate", retimed.rate}};
    }
    const double t_write = clock.lap_ms() + done.write_ms;

    report["written"] = true;
    report["output_frames"] = done.output_frames;
    report["output_seconds"] = out_seconds;
    report["duration_error_samples"] = static_cast<double>(done.output_frames) - guide_seconds * rate;
    report["clipped_samples"] = written.clipped_samples;
    report["warnings"] = warnings;
    report["jumps"] = stats.jumps;
    report["sections"] = stats.sections;
    report["timing_ms"] = {{"read", t_read}, {"features", t_features}, {"dtw", t_dtw},
                           {"warp", t_warp}, {"write", t_write},       {"total", clock.total_ms()}};
    if (!r.report.empty()) av::write_text_file(r.report, report.dump(2) + "\n");

    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    std::printf(
        "%s -> %s: follows %s; %.3f s -> %.3f s (guide %.3f s), local rate %.2f .. %.2f, "
        "confidence %.2f, %zu poor segment%s; %.0f ms\n",
        r.dub.c_str(), r.output.c_str(), r.guide.c_str(), dub_seconds, out_seconds, guide_seconds,
        map.min_rate(), map.max_rate(), confidence, warnings.size() - (matched ? 0 : 1),
        warnings.size() - (matched ? 0 : 1) == 1 ? "" : "s", clock.total_ms());
    if (!r.retime_motion.empty())
        std::printf("%s -> %s: retimed to follow the dub, %zu -> %zu frames at %s fps\n",
                    r.retime_motion[0].c_str(), r.retime_motion[1].c_str(), retimed.input_frames,
                    retimed.output_frames, format_number(retimed.rate).c_str());
    return 0;
}

}  // namespace

RunCommand add_align_command(CLI::App& app) {
    auto req = std::make_shared<AlignRequest>();
    auto* cmd = app.add_subcommand("align", "Warp DUB so that its timing follows GUIDE (dubbing, lip-sync)");
    cmd->add_option("GUIDE", req->guide, "guide take: audio, or a video whose audio is used")->required();
    cmd->add_option("DUB", req->dub, "the take to warp: audio, or the audio of a video")->required();
    cmd->add_option("OUT", req->output, "warped dub (audio; the container follows the extension)")
        ->required();
    cmd->add_option("--max-shift", req->max_shift, "how far (s) the timing may wander from a uniform fit")
        ->capture_default_str()
        ->type_name("S");
    cmd->add_option("--max-rate", req->max_rate, "largest local stretch or squeeze, > 1, <= 4")
        ->capture_default_str()
        ->type_name("R");
    cmd->add_option("--map-out", req->map_out,
                    "write the map dub time -> guide time (CSV, or JSON by extension)")
        ->type_name("F.csv|F.json");
    cmd->add_option("--map-in", req->map_in, "apply this saved map instead of aligning")->type_name("F");
    cmd->add_option("--protect", req->protect, "keep this region of the dub (seconds) at rate 1; repeatable")
        ->type_name("A-B");
    cmd->add_option("--retime-motion", req->retime_motion,
                    "retime a motion/parameter track made for GUIDE so that it follows DUB")
        ->expected(2)
        ->type_name("IN OUT");
    cmd->add_option("--report", req->report, "write the alignment, its quality and timings as JSON")
        ->type_name("F.json");
    cmd->add_option("--min-confidence", req->min_confidence, "below this the dub is taken as unrelated")
        ->capture_default_str();
    cmd->add_flag("--force", req->force, "write the output even when the dub does not match the guide");
    add_threads_option(cmd, req->threads);
    return [req]() { return run_align(*req); };
}

}  // namespace tfwarp
