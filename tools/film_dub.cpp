// A dub laid into a film: the film's picture (and, with --keep-original, its own audio) copied
// packet for packet, the dub fitted to it (`sync --to FILM`) or aligned to its dialogue
// (`align FILM DUB OUT`) encoded as its audio.
#include <algorithm>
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
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "verbosity.hpp"
#include "warp/stopwatch.hpp"
#include "warp/stretch_limits.hpp"
#include "worker_threads.hpp"

namespace tfwarp {

int run_sync_film_to_reference(const SyncRequest& request);  // film_retime.cpp

namespace {

av::FilmVideo picture_of(const std::string& film, const std::string& role) {
    try {
        return av::media_plugin().probe_film_video(film, -1);
    } catch (const av::Error& e) {
        throw av::Error(std::string(e.what()) + " (the " + role + " must be a film, as OUT is one)");
    }
}

// The whole film's span in film time: from the earliest stream's start (a soundtrack may begin
// before the first frame) to the latest one's end.
struct FilmSpan {
    double start = 0.0, seconds = 0.0;
};

FilmSpan span_of(const std::string& film, const av::FilmVideo& v) {
    double begin = 0.0, end = v.seconds;
    for (const av::MediaStream& s : av::media_plugin().probe_media(film).streams) {
        if (s.type != "audio" || s.duration <= 0) continue;
        begin = std::min(begin, s.start_time - v.start_seconds);
        end = std::max(end, s.start_time - v.start_seconds + s.duration);
    }
    return {begin, end - begin};
}

av::FilmWriteResult lay_into(const std::string& film, const std::string& output, warp::Track dub,
                             double start, const FilmOptions& o) {
    av::FilmCopyParams p;
    p.film = film;
    p.output = output;
    p.audio.push_back({std::move(dub), start, o.language, ""});
    p.keep_original_audio = o.keep_original;
    return av::media_plugin().write_film_copy(p);
}

}  // namespace

int run_sync_film(const SyncRequest& request) {
    if (request.beats) throw av::Error(request.output + ": --beats writes motion, not a film");
    if (av::is_film_path(request.input)) return run_sync_film_to_reference(request);
    av::declare_files({request.input, request.reference, request.markers.value_or("")},
                      {request.output, request.report});
    warp::Stopwatch clock;
    const av::FilmVideo v = picture_of(request.reference, "reference");
    const FilmSpan span = span_of(request.reference, v);
    AudioFileInput in = open_sync_input(request.input, "dub");
    const warp::Track dub = read_whole(in);
    warp::MarkerLimits limits{warp::kAudioMinRatio, warp::kAudioMaxRatio};
    const warp::TimeMap map =
        request.markers ? av::read_marker_time_map(*request.markers, dub.seconds(), span.seconds, limits)
                        : warp::TimeMap::from_durations(dub.seconds(), span.seconds);
    warp::check_audio_fit(span.seconds / dub.seconds(),
                          "fitting " + request.input + " to " + request.reference);
    warn_audio_quality("fitting the dub to the film: the local rates " + format_number(map.min_rate()) +
                           " .. " + format_number(map.max_rate()),
                       map.min_rate(), map.max_rate());
    const auto frames = static_cast<std::size_t>(std::llround(span.seconds * dub.rate));
    const av::FilmWriteResult done = lay_into(
        request.reference, request.output,
        warp_track(dub, map, frames, threads_or_default(request.threads), request.method == "resample"),
        span.start, request.film);
    FilmReport report;
    report.input = request.input;
    report.output = request.output;
    report.reference = request.reference;
    report.picture = "copied";
    report.input_seconds = dub.seconds();
    report.output_seconds = span.seconds;
    report.input_frames = static_cast<long long>(dub.frames());
    report.output_frames = done.video_frames;
    report.fps = v.fps.num > 0 ? static_cast<double>(v.fps.num) / v.fps.den : 0.0;
    report.factor = span.seconds / dub.seconds();
    report.audio.push_back(request.input + ", fitted");
    if (request.film.keep_original) report.audio.push_back(request.reference + "'s own audio, copied");
    report.audio_samples = done.audio_samples;
    report.copied_packets = done.copied_packets;
    report.timing_ms = clock.total_ms();
    if (!request.report.empty()) write_report(request.report, report);
    std::fprintf(
        summary_file(),
        "%s -> %s: %.3f s fitted to %s (%.3f s, factor %s), its picture copied (%lld packets); %.0f ms\n",
        request.input.c_str(), request.output.c_str(), dub.seconds(), request.reference.c_str(), span.seconds,
        format_number(report.factor).c_str(), done.copied_packets, report.timing_ms);
    return 0;
}

AudioFileWarpResult lay_aligned_dub(const AlignRequest& request, AudioFileInput& dub,
                                    const warp::TimeMap& map) {
    const av::FilmVideo v = picture_of(request.guide, "guide");
    const warp::Track whole = read_whole(dub);
    const auto warped_frames = static_cast<std::size_t>(std::llround(map.output_seconds() * whole.rate));
    warp::Track warped = warp_track(whole, map, warped_frames, threads_or_default(request.threads));
    // The map's output is the guide's time, which starts where the dialogue stream does.
    double guide_start = 0.0;
    for (const av::MediaStream& s : av::media_plugin().probe_media(request.guide).streams)
        if (s.type == "audio" && (request.film.stream < 0 ? s.is_default : s.index == request.film.stream))
            guide_start = s.start_time;
    AudioFileWarpResult result;
    result.input_frames = whole.frames();
    result.output_frames = warped_frames;
    lay_into(request.guide, request.output, std::move(warped), guide_start - v.start_seconds, request.film);
    return result;
}

}  // namespace tfwarp
