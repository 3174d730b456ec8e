// tfwarp sync IN OUT --to REF: IN stretched so that its duration equals REF's, to the sample
// (audio) or frame (motion), optionally through markers (design §7).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "audio_ratio_range.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/film.hpp"
#include "av/markers_csv.hpp"
#include "av/time_map_file.hpp"
#include "film_commands.hpp"
#include "motion_commands.hpp"
#include "motion_input.hpp"
#include "motion_retime.hpp"
#include "report_json.hpp"
#include "reports.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "sync_beats.hpp"
#include "sync_commands.hpp"
#include "sync_reference.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/stopwatch.hpp"
#include "warp/stretch_limits.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

std::string grid_note(double error_frames, const std::string& unit) {
    if (std::abs(error_frames) < 1e-6) return "exact (0 " + unit + ")";
    const char* one = unit == "samples" ? "sample" : "frame";
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%+.3f %s: the %s grid cannot hit the reference's duration exactly; "
                  "the nearest whole %s is within half a %s",
                  error_frames, unit.c_str(), one, one, one);
    return buf;
}

void check_sync_paths(const SyncRequest& request) {
    if (is_motion_path(request.input)) check_motion_output(request.input, request.output);
    av::declare_files({request.input, request.reference, request.markers.value_or("")},
                      {request.output, request.report});
}

// IN's length, and the audio opened to be streamed through the warp or the varispeed.
struct SyncInput {
    bool motion = false;
    double seconds = 0.0, rate = 0.0;
    std::size_t frames = 0;
    std::optional<AudioFileInput> audio;
};

SyncInput open_input(const std::string& path) {
    SyncInput in;
    in.motion = is_motion_path(path);
    if (in.motion) {
        const RetimeResult m = probe_motion_file(path);
        in.seconds = m.input_seconds;
        in.rate = m.rate;
        in.frames = m.input_frames;
    } else {
        in.audio.emplace(open_sync_input(path, "input"));
        in.rate = in.audio->info().rate;
        in.frames = in.audio->info().frames;
        in.seconds = static_cast<double>(in.frames) / in.rate;
    }
    return in;
}

double checked_factor(const SyncRequest& request, const SyncInput& in, const Reference& ref) {
    const double factor = ref.seconds / in.seconds;
    if (in.motion) return factor;
    warp::check_audio_fit(factor, "fitting " + request.input + " (" + format_number(in.seconds) + " s) to " +
                                      request.reference + " (" + format_number(ref.seconds) + " s)");
    warn_audio_quality("the factor " + format_number(factor), factor, factor);
    return factor;
}

struct SyncOutput {
    std::size_t frames = 0;
    std::size_t jumps = 0;  // audio, --method lct
};

// Block by block, as `stretch` does: memory stays a few sections whatever the length. Resampled,
// the pitch follows the speed.
SyncOutput sync_audio(const SyncRequest& request, SyncInput& in, const warp::TimeMap& map,
                      std::size_t out_frames) {
    AudioFileWarpParams params;
    params.threads = threads_or_default(request.threads);
    params.before_commit = [&](float peak) { refuse_silence(request.input, "input", peak); };
    const AudioFileWarpResult done =
        request.method == "resample"
            ? varispeed_audio_file(*in.audio, request.output, map, out_frames, params)
            : warp_audio_file(*in.audio, request.output,
                              warp::OutputClock::from_map(map, in.rate, in.frames, out_frames), out_frames,
                              params);
    return SyncOutput{done.output_frames, done.stats.jumps};
}

// Slower or faster, every frame of the motion kept in order.
std::size_t resample_motion(const SyncRequest& request, const warp::TimeMap& map, double in_seconds,
                            double ref_seconds) {
    std::vector<warp::TimePoint> inverse;
    for (const auto& p : map.points()) inverse.push_back({p.output_seconds, p.input_seconds});
    return retime_motion_file(request.input, request.output,
                              warp::TimeMap::from_points(inverse, ref_seconds, in_seconds))
        .output_frames;
}

// Whole cycles, through the motion front end's stretch; 0 frames when it failed.
std::size_t stretch_motion(const SyncRequest& request, const warp::TimeMap& map, double rate,
                           std::size_t out_frames, int& status) {
    StretchRequest s;
    s.input = request.input;
    s.output = request.output;
    s.length = static_cast<long long>(out_frames);
    s.threads = request.threads;
    std::string map_file;
    if (request.markers) {
        map_file = request.output + ".sync-map.csv";
        av::FileSet scratch;  // read back at once, not one of the command's outputs
        av::write_time_map_csv(map_file, map);
        scratch.commit();
        s.length.reset();
        s.timemap = map_file;
        s.duration = static_cast<double>(out_frames) / rate;
    }
    std::size_t written = 0;
    status = run_stretch_motion(s, &written);
    if (!map_file.empty()) std::filesystem::remove(map_file);
    return status == 0 ? written : 0;
}

SyncReport sync_report(const SyncRequest& request, const SyncInput& in, const Reference& ref, double factor,
                       const SyncOutput& out, const warp::TimeMap& map) {
    SyncReport report;
    report.input = request.input;
    report.output = request.output;
    report.reference = request.reference;
    report.reference_kind = ref.kind;
    report.reference_duration_from = ref.which;
    report.reference_seconds = ref.seconds;
    if (ref.frames >= 0) report.reference_frames = ref.frames;
    if (ref.rate > 0) report.reference_rate = ref.rate;
    report.input_seconds = in.seconds;
    report.input_frames = in.frames;
    report.rate = in.rate;
    report.factor = factor;
    report.method = request.method;
    report.output_frames = out.frames;
    report.output_seconds = static_cast<double>(out.frames) / in.rate;
    const double error_frames = static_cast<double>(out.frames) - ref.seconds * in.rate;
    (in.motion ? report.duration_error_frames : report.duration_error_samples) = error_frames;
    report.duration_error_seconds = report.output_seconds - ref.seconds;
    report.exact = std::abs(error_frames) < 1e-6;
    report.duration_note = grid_note(error_frames, in.motion ? "frames" : "samples");
    if (!in.motion && request.method == "lct") report.jumps = out.jumps;
    if (request.markers) {
        report.markers = *request.markers;
        report.map_points = map_points_of(map);
    }
    return report;
}

int run_sync(const SyncRequest& request) {
    if (av::is_film_path(request.output)) return run_sync_film(request);
    check_film_only_options(request.output, request.film);
    check_sync_paths(request);
    if (request.beats) return run_sync_beats(request);
    warp::Stopwatch clock;
    const Reference ref = probe_reference(request);
    SyncInput in = open_input(request.input);
    const double factor = checked_factor(request, in, ref);
    const warp::MarkerLimits limits{in.motion ? 0.0 : warp::kAudioMinRatio,
                                    in.motion ? HUGE_VAL : warp::kAudioMaxRatio};
    const warp::TimeMap map =
        request.markers ? av::read_marker_time_map(*request.markers, in.seconds, ref.seconds, limits)
                        : warp::TimeMap::from_durations(in.seconds, ref.seconds);
    const auto out_frames = static_cast<std::size_t>(std::llround(ref.seconds * in.rate));
    if (out_frames == 0)
        throw av::Error(request.reference + ": the reference is shorter than one frame of the input");

    SyncOutput out;
    if (!in.motion) {
        out = sync_audio(request, in, map, out_frames);
    } else if (request.method == "resample") {
        out.frames = resample_motion(request, map, in.seconds, ref.seconds);
    } else {
        int status = 0;
        out.frames = stretch_motion(request, map, in.rate, out_frames, status);
        if (status != 0) return status;
    }
    SyncReport report = sync_report(request, in, ref, factor, out, map);
    report.timing_ms = clock.total_ms();
    if (!request.report.empty()) write_report(request.report, report);
    if (quiet()) return 0;
    std::printf(
        "%s -> %s: %.6f s -> %.6f s to fit %s (%.6f s, %s), factor %s, %zu -> %zu %s at %s/s; "
        "duration error %s\n",
        request.input.c_str(), request.output.c_str(), in.seconds, report.output_seconds,
        request.reference.c_str(), ref.seconds, ref.which.c_str(), format_number(factor).c_str(), in.frames,
        out.frames, in.motion ? "frames" : "samples", format_number(in.rate).c_str(),
        report.duration_note.c_str());
    return 0;
}

}  // namespace

RunCommand add_sync_command(CLI::App& app) {
    auto req = std::make_shared<SyncRequest>();
    auto* cmd =
        app.add_subcommand("sync", "Stretch IN so that its duration equals REF's (to the sample or frame)");
    cmd->add_option("IN", req->input, "audio, motion (.bvh, .csv), or a film to retime")->required();
    cmd->add_option("OUT", req->output,
                    "output, the same kind as IN; a film (.mp4/.m4v/.mov/.mkv) when IN or REF is one")
        ->required();
    cmd->add_option("--to", req->reference, "REF: audio, motion, or any video/audio file FFmpeg reads")
        ->required()
        ->type_name("REF");
    cmd->add_option("--ref-stream", req->ref_stream,
                    "use REF's audio or video stream's duration (default: the longest)")
        ->type_name("audio|video")
        ->check(CLI::IsMember({"audio", "video"}));
    cmd->add_option("--markers", req->markers, "CSV lines in_s,ref_s: IN's event at in_s lands at ref_s")
        ->type_name("FILE.csv");
    cmd->add_option("--method", req->method, "lct (keep pitch / cadence) or resample (speed up or slow down)")
        ->capture_default_str()
        ->type_name("lct|resample")
        ->check(CLI::IsMember({"lct", "resample"}));
    cmd->add_option("--report", req->report, "write durations, factor and error as JSON")
        ->type_name("FILE.json");
    cmd->add_flag("--beats", req->beats,
                  "motion to a soundtrack: footfalls on its beats where the tempo allows, then its duration");
    cmd->add_option("--audio", req->film.audio,
                    "a film fitted to REF: REF's audio (default when REF is audio), its own warped, or both")
        ->check(CLI::IsMember({"ref", "own", "both"}));
    add_film_encode_options(cmd, req->film);
    add_film_audio_options(cmd, req->film);
    add_threads_option(cmd, req->threads);
    return [req]() { return run_sync(*req); };
}

}  // namespace tfwarp
