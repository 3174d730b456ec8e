// A film fitted to a length (`stretch`) or to a voice (`sync --to`): its picture retimed by the
// map, every audio stream of it warped by the same map, or REF's audio put in its place.
#include <cmath>
#include <cstdio>

#include "audio_ratio_range.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/markers_csv.hpp"
#include "av/media_plugin.hpp"
#include "film_audio.hpp"
#include "film_commands.hpp"
#include "film_report.hpp"
#include "report_json.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "sync_reference.hpp"
#include "verbosity.hpp"
#include "warp/stopwatch.hpp"
#include "warp/stretch_limits.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

double fps_of(const av::FilmVideo& v) { return static_cast<double>(v.fps.num) / v.fps.den; }

av::FilmVideo probe_picture(const std::string& path) {
    av::FilmVideo v;
    try {
        v = av::media_plugin().probe_film_video(path, -1);
    } catch (const av::Error& e) {
        throw av::Error(std::string(e.what()) +
                        " (a film output needs a picture; write audio as .wav or .flac)");
    }
    if (v.fps.num <= 0 || v.fps.den <= 0) throw av::Error(path + ": the video states no frame rate");
    return v;
}

// Each audio stream of the film on film time, warped along `map` to the output's duration.
void add_own_audio(const std::string& film, const av::FilmVideo& v, const warp::TimeMap& map,
                   double out_seconds, unsigned threads, bool varispeed, av::FilmRetimeParams& p,
                   FilmReport& report) {
    for (const FilmAudioStream& s : film_audio_streams(film)) {
        warp::Track t = film_audio_on_film_time(film, s.index, v.start_seconds);
        place_track(t, 0.0, static_cast<std::size_t>(std::llround(map.input_seconds() * t.rate)));
        const auto frames = static_cast<std::size_t>(std::llround(out_seconds * t.rate));
        p.audio.push_back({warp_track(t, map, frames, threads, varispeed), 0.0, s.language, ""});
        report.audio.push_back(film + " stream " + std::to_string(s.index) + ", warped");
    }
}

int write_retimed(const std::string& input, const av::FilmVideo& v, av::FilmRetimeParams& p,
                  const FilmOptions& o, FilmReport& report, const std::string& report_path,
                  warp::Stopwatch& clock) {
    p.film = input;
    p.video_stream = v.stream;
    p.fps = v.fps;
    p.sampling = o.frames == "blend" ? av::FrameSampling::Blend : av::FrameSampling::Nearest;
    p.crf = o.crf;
    p.preset = o.preset;
    const av::FilmWriteResult done = av::media_plugin().write_film_retimed(p);
    report.input = input;
    report.output = p.output;
    report.picture = "retimed";
    report.frames = o.frames;
    report.input_seconds = v.seconds;
    report.input_frames = v.frames;
    report.output_frames = done.video_frames;
    report.output_seconds = done.video_seconds;
    report.fps = fps_of(v);
    report.factor = done.video_seconds / v.seconds;
    report.audio_samples = done.audio_samples;
    report.timing_ms = clock.total_ms();
    if (!report_path.empty()) write_report(report_path, report);
    std::fprintf(
        summary_file(),
        "%s -> %s: %.3f s -> %.3f s (x%s), %lld -> %lld frames at %s fps (%s), %zu audio track%s; %.0f ms\n",
        input.c_str(), p.output.c_str(), v.seconds, done.video_seconds, format_number(report.factor).c_str(),
        v.frames, done.video_frames, format_number(report.fps).c_str(), o.frames.c_str(), p.audio.size(),
        p.audio.size() == 1 ? "" : "s", report.timing_ms);
    return 0;
}

}  // namespace

void check_film_only_options(const std::string& output, const FilmOptions& o) {
    if (av::is_film_path(output)) return;
    if (o.keep_original)
        throw av::Error(output + ": --keep-original needs a film output (.mp4/.m4v/.mov/.mkv)");
    if (!o.audio.empty()) throw av::Error(output + ": --audio needs a film output (.mp4/.m4v/.mov/.mkv)");
}

int run_stretch_film(const StretchRequest& request) {
    check_stretch_options(request);
    av::declare_files({request.input, request.timemap.value_or("")}, {request.output, request.report});
    warp::Stopwatch clock;
    const av::FilmVideo v = probe_picture(request.input);
    const double fps = fps_of(v);
    const auto in_frames = static_cast<std::size_t>(std::max(1LL, std::llround(v.seconds * fps)));
    // The film's audio goes through the engine, so a film takes audio's range.
    const StretchTarget target =
        resolve_stretch_target(request, in_frames, fps, kAudioMinRatio, kAudioMaxRatio, "film");
    warn_when_audio_stretch_degrades(request, target, in_frames);
    av::FilmRetimeParams p;
    p.output = request.output;
    p.map = target.map;
    p.frames = static_cast<long long>(target.output_frames);
    FilmReport report;
    add_own_audio(request.input, v, target.map, static_cast<double>(p.frames) / fps,
                  threads_or_default(request.threads), false, p, report);
    return write_retimed(request.input, v, p, request.film, report, request.report, clock);
}

// IN a film, OUT a film: IN's picture fitted to REF's duration (or through markers).
int run_sync_film_to_reference(const SyncRequest& request) {
    av::declare_files({request.input, request.reference, request.markers.value_or("")},
                      {request.output, request.report});
    warp::Stopwatch clock;
    const Reference ref = probe_reference(request);
    const av::FilmVideo v = probe_picture(request.input);
    const double fps = fps_of(v);
    av::FilmRetimeParams p;
    p.output = request.output;
    p.frames = std::llround(ref.seconds * fps);
    if (p.frames <= 0)
        throw av::Error(request.reference + ": the reference is shorter than one frame of the film");
    const double out_seconds = static_cast<double>(p.frames) / fps;
    warp::MarkerLimits limits{warp::kAudioMinRatio, warp::kAudioMaxRatio};
    p.map = request.markers ? av::read_marker_time_map(*request.markers, v.seconds, out_seconds, limits)
                            : warp::TimeMap::from_durations(v.seconds, out_seconds);
    const std::string mode = !request.film.audio.empty() ? request.film.audio
                             : ref.kind == "audio"       ? "ref"
                                                         : "own";
    FilmReport report;
    report.reference = request.reference;
    if (mode != "own") {
        if (is_motion_path(request.reference))
            throw av::Error(request.reference + ": --audio " + mode + ": REF has no audio");
        AudioFileInput in = open_sync_input(request.reference, "reference");
        warp::Track t = read_whole(in);
        place_track(t, 0.0, static_cast<std::size_t>(std::llround(out_seconds * t.rate)));
        p.audio.push_back({std::move(t), 0.0, request.film.language, ""});
        report.audio.push_back(request.reference + ", as it is");
    }
    if (mode != "ref")
        add_own_audio(request.input, v, p.map, out_seconds, threads_or_default(request.threads),
                      request.method == "resample", p, report);
    return write_retimed(request.input, v, p, request.film, report, request.report, clock);
}

}  // namespace tfwarp
