// tfwarp sync IN OUT --to REF: IN stretched so that its duration equals REF's, to the sample
// (audio) or frame (motion), optionally through markers (design §7).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "av/atomic_file.hpp"
#include "av/audio_file.hpp"
#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "av/markers_csv.hpp"
#include "av/media_plugin.hpp"
#include "av/text_file.hpp"
#include "av/time_map_csv.hpp"
#include "motion_commands.hpp"
#include "motion_retime.hpp"
#include "stopwatch.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "sync_beats.hpp"
#include "sync_commands.hpp"
#include "warp/audio_stretcher.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

constexpr double kMinRatio = 0.25, kMaxRatio = 4.0;

struct Reference {
    double seconds = 0.0;
    std::string kind;       // "audio", "motion", "media"
    double rate = 0.0;      // samples or frames per second, 0 for a container duration
    long long frames = -1;  // exact count where known
    std::string which;      // how the duration was chosen
};

Reference probe_reference(const SyncRequest& r) {
    Reference ref;
    if (is_motion_path(r.reference)) {
        if (!r.ref_stream.empty()) throw av::Error("--ref-stream applies to media files, not to motion");
        const RetimeResult m = probe_motion_file(r.reference);
        ref.seconds = m.input_seconds;
        ref.kind = "motion";
        ref.rate = m.rate;
        ref.frames = static_cast<long long>(m.input_frames);
        ref.which = "motion frames";
        return ref;
    }
    if (r.ref_stream.empty() || r.ref_stream == "audio") {
        try {
            const av::AudioInfo info = av::probe_audio_file(r.reference);
            ref.seconds = info.seconds;
            ref.kind = "audio";
            ref.rate = info.rate;
            ref.frames = static_cast<long long>(info.frames);
            ref.which = "audio samples";
            if (info.frames == 0) throw av::Error(r.reference + ": the reference has no samples");
            return ref;
        } catch (const av::Error&) {
            // A WAV/FLAC/OGG/AIFF that libsndfile refuses (truncated, empty) is broken, not a
            // container for FFmpeg to guess at; anything else goes to FFmpeg below.
            if (av::is_sndfile_extension(r.reference)) throw;
        }
    }
    const av::MediaInfo info = av::media_plugin().probe_media(r.reference);
    ref.kind = "media";
    if (r.ref_stream == "audio") {
        ref.seconds = info.audio_duration;
        ref.which = "the audio stream";
        for (const av::MediaStream& s : info.streams)
            if (s.type == "audio" && s.is_default) ref.rate = s.sample_rate;
    } else if (r.ref_stream == "video") {
        ref.seconds = info.video_duration;
        ref.which = "the video stream";
        for (const av::MediaStream& s : info.streams)
            if (s.type == "video" && s.is_default) ref.rate = s.fps;
    } else {
        ref.seconds = info.duration();
        ref.which = "the longest stream";
    }
    if (!(ref.seconds > 0))
        throw av::Error(r.reference + ": no duration for " + ref.which +
                        (r.ref_stream.empty() ? "" : " (is there one?)"));
    return ref;
}

std::string grid_note(double error_frames, const std::string& unit) {
    if (std::abs(error_frames) < 1e-6) return "exact (0 " + unit + ")";
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%+.3f %s: the %s grid cannot hit the reference's duration exactly; "
                  "the nearest whole %s is within half a %s",
                  error_frames, unit.c_str(), unit == "samples" ? "sample" : "frame",
                  unit == "samples" ? "sample" : "frame", unit == "samples" ? "sample" : "frame");
    return buf;
}

int run_sync(const SyncRequest& r) {
    if (r.method != "lct" && r.method != "resample")
        throw av::Error("--method " + r.method + ": expected lct or resample");
    if (!r.ref_stream.empty() && r.ref_stream != "audio" && r.ref_stream != "video")
        throw av::Error("--ref-stream " + r.ref_stream + ": expected audio or video");
    av::check_output_path(r.input, r.output);
    if (!r.report.empty()) {
        if (r.report == r.output) throw av::Error(r.report + ": the report would overwrite the output");
        av::check_output_path(r.input, r.report);
    }
    if (r.beats) return run_sync_beats(r);
    Stopwatch clock;
    const Reference ref = probe_reference(r);
    const bool motion = is_motion_path(r.input);

    double in_seconds = 0, in_rate = 0;
    std::size_t in_frames = 0;
    std::optional<AudioFileInput> audio;  // streamed through the warp or the varispeed
    if (motion) {
        const RetimeResult m = probe_motion_file(r.input);
        in_seconds = m.input_seconds;
        in_rate = m.rate;
        in_frames = m.input_frames;
    } else {
        audio.emplace(open_sync_input(r.input, "input"));
        in_rate = audio->info().rate;
        in_frames = audio->info().frames;
        in_seconds = static_cast<double>(in_frames) / in_rate;
    }
    const double factor = ref.seconds / in_seconds;
    if (!(factor >= kMinRatio && factor <= kMaxRatio))
        throw av::Error("fitting " + r.input + " (" + format_number(in_seconds) + " s) to " + r.reference +
                        " (" + format_number(ref.seconds) + " s) needs a factor " + format_number(factor) +
                        ", outside the supported " + format_number(kMinRatio) + " .. " +
                        format_number(kMaxRatio));
    warp::MarkerLimits limits{kMinRatio, kMaxRatio};
    const warp::TimeMap map = r.markers
                                  ? av::read_marker_time_map(*r.markers, in_seconds, ref.seconds, limits)
                                  : warp::TimeMap::from_durations(in_seconds, ref.seconds);
    const double wanted = ref.seconds * in_rate;
    const auto out_frames = static_cast<std::size_t>(std::llround(wanted));
    if (out_frames == 0)
        throw av::Error(r.reference + ": the reference is shorter than one frame of the input");

    std::size_t produced = 0;
    std::size_t jumps = 0;
    if (!motion) {
        // Block by block, as `stretch` does: memory stays a few sections whatever the length.
        AudioFileWarpParams params;
        params.threads = threads_or_default(r.threads);
        params.before_commit = [&](float peak) { refuse_silence(r.input, "input", peak); };
        const AudioFileWarpResult done =
            r.method == "resample"
                ? varispeed_audio_file(*audio, r.output, map, out_frames,
                                       params)  // the pitch follows the speed
                : warp_audio_file(*audio, r.output,
                                  warp::OutputClock::from_map(map, in_rate, in_frames, out_frames),
                                  out_frames, params);
        jumps = done.stats.jumps;
        produced = done.output_frames;
    } else if (r.method == "resample") {
        // Slower or faster, every frame of the motion kept in order.
        const RetimeResult m =
            retime_motion_file(r.input, r.output,
                               warp::TimeMap::from_points(
                                   [&] {
                                       std::vector<warp::TimePoint> inv;
                                       for (const auto& p : map.points())
                                           inv.push_back({p.output_seconds, p.input_seconds});
                                       return inv;
                                   }(),
                                   ref.seconds, in_seconds));
        produced = m.output_frames;
    } else {
        // Whole cycles, through the motion front end's stretch.
        StretchRequest s;
        s.input = r.input;
        s.output = r.output;
        s.length = static_cast<long long>(out_frames);
        s.threads = r.threads;
        std::string map_file;
        if (r.markers) {
            map_file = r.output + ".sync-map.csv";
            av::write_time_map_csv(map_file, map);
            s.length.reset();
            s.timemap = map_file;
            s.duration = static_cast<double>(out_frames) / in_rate;
        }
        const int rc = run_stretch_motion(s);
        if (!map_file.empty()) std::filesystem::remove(map_file);
        if (rc != 0) return rc;
        produced = probe_motion_file(r.output).input_frames;
    }

    const std::string unit = motion ? "frames" : "samples";
    const double error_frames = static_cast<double>(produced) - wanted;
    const std::string note = grid_note(error_frames, unit);
    const double out_seconds = static_cast<double>(produced) / in_rate;
    if (!r.report.empty()) {
        nlohmann::json j;
        j["input"] = r.input;
        j["output"] = r.output;
        j["reference"] = r.reference;
        j["reference_kind"] = ref.kind;
        j["reference_duration_from"] = ref.which;
        j["reference_seconds"] = ref.seconds;
        if (ref.frames >= 0) j["reference_frames"] = ref.frames;
        if (ref.rate > 0) j["reference_rate"] = ref.rate;
        j["input_seconds"] = in_seconds;
        j["input_frames"] = in_frames;
        j["rate"] = in_rate;
        j["factor"] = factor;
        j["method"] = r.method;
        j["output_frames"] = produced;
        j["output_seconds"] = out_seconds;
        j["duration_error_" + unit] = error_frames;
        j["duration_error_seconds"] = out_seconds - ref.seconds;
        j["exact"] = std::abs(error_frames) < 1e-6;
        j["duration_note"] = note;
        if (!motion && r.method == "lct") j["jumps"] = jumps;
        if (r.markers) {
            j["markers"] = *r.markers;
            nlohmann::json pts = nlohmann::json::array();
            for (const auto& p : map.points()) pts.push_back({p.input_seconds, p.output_seconds});
            j["map_points"] = pts;
        }
        j["timing_ms"] = clock.total_ms();
        av::write_text_file(r.report, j.dump(2) + "\n");
    }
    std::printf(
        "%s -> %s: %.6f s -> %.6f s to fit %s (%.6f s, %s), factor %s, %zu -> %zu %s at %s/s; "
        "duration error %s\n",
        r.input.c_str(), r.output.c_str(), in_seconds, out_seconds, r.reference.c_str(), ref.seconds,
        ref.which.c_str(), format_number(factor).c_str(), in_frames, produced, unit.c_str(),
        format_number(in_rate).c_str(), note.c_str());
    return 0;
}

}  // namespace

RunCommand add_sync_command(CLI::App& app) {
    auto req = std::make_shared<SyncRequest>();
    auto markers = std::make_shared<std::string>();
    auto* cmd =
        app.add_subcommand("sync", "Stretch IN so that its duration equals REF's (to the sample or frame)");
    cmd->add_option("IN", req->input, "audio, or motion (.bvh, .csv)")->required();
    cmd->add_option("OUT", req->output, "output, the same kind as IN")->required();
    cmd->add_option("--to", req->reference, "REF: audio, motion, or any video/audio file FFmpeg reads")
        ->required()
        ->type_name("REF");
    cmd->add_option("--ref-stream", req->ref_stream,
                    "use REF's audio or video stream's duration (default: the longest)")
        ->type_name("audio|video");
    auto* m =
        cmd->add_option("--markers", *markers, "CSV lines in_s,ref_s: IN's event at in_s lands at ref_s")
            ->type_name("FILE.csv");
    cmd->add_option("--method", req->method, "lct (keep pitch / cadence) or resample (speed up or slow down)")
        ->capture_default_str()
        ->type_name("lct|resample");
    cmd->add_option("--report", req->report, "write durations, factor and error as JSON")
        ->type_name("FILE.json");
    cmd->add_flag("--beats", req->beats,
                  "motion to a soundtrack: footfalls on its beats where the tempo allows, then its duration");
    add_threads_option(cmd, req->threads);
    return [req, markers, m]() {
        SyncRequest r = *req;
        if (m->count()) r.markers = *markers;
        return run_sync(r);
    };
}

}  // namespace tfwarp
