// sync --beats (issue 5): footfalls onto beats by a map of bounded pace change, then the
// duration by whole cycles (lct) or by the map itself (resample).
#include "sync_beats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>
#include <limits>

#include <nlohmann/json.hpp>

#include "av/error.hpp"
#include "av/motion_stream.hpp"
#include "av/text_file.hpp"
#include "motion_commands.hpp"
#include "motion_retime.hpp"
#include "stopwatch.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "warp/beat_map.hpp"
#include "warp/beats.hpp"
#include "warp/footfalls.hpp"

namespace tfwarp {

namespace {

std::vector<double> footfalls_of(const av::MotionStream& m) {
    return warp::detect_footfalls(m.skeleton, m.raw).times;
}

nlohmann::json nan_to_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

int run_sync_beats(const SyncRequest& r) {
    if (!is_motion_path(r.input)) throw av::Error("--beats places a motion's footfalls: IN must be .bvh");
    if (r.markers) throw av::Error("--beats and --markers both decide the timing: give one");
    if (is_motion_path(r.reference)) throw av::Error("--beats needs a soundtrack as REF, not motion");
    Stopwatch clock;
    const av::MotionStream in = av::read_motion(r.input);
    if (in.skeleton.joints.empty())
        throw av::Error(r.input + ": --beats needs a skeleton (BVH) to find footfalls");
    const double fps = in.raw.rate, in_seconds = in.raw.seconds();
    // The soundtrack read block by block into its onset frames (a long one is never whole).
    AudioFileInput music = open_sync_input(r.reference, "soundtrack");
    const av::AudioInfo& info = music.info();
    const double ref_seconds = static_cast<double>(info.frames) / info.rate;
    const double factor = ref_seconds / in_seconds;
    if (!(factor >= 0.25 && factor <= 4.0))
        throw av::Error("fitting " + r.input + " (" + format_number(in_seconds) + " s) to " + r.reference +
                        " (" + format_number(ref_seconds) + " s) needs a factor " + format_number(factor) +
                        ", outside the supported 0.25 .. 4");

    const warp::BeatParams beat_params;
    const warp::FeatureFrames onsets =
        stream_features(music, "soundtrack", warp::onset_feature_params(beat_params.hop_seconds));
    const warp::Beats beats = warp::track_beats(onsets, beat_params);
    const warp::Footfalls falls = warp::detect_footfalls(in.skeleton, in.raw);
    const bool resample = r.method == "resample";
    // resample: the map fits the duration itself, its pace measured against the factor. lct:
    // the same pinned map when its pace stays within range of the motion's own cadence (every
    // frame kept, no seam); otherwise the cadence is kept near 1, the footfalls anchored, and
    // the duration fitted afterwards by whole cycles.
    warp::BeatMap bm =
        warp::plan_beat_map(falls.times, beats.times, in_seconds, ref_seconds, resample ? factor : 1.0);
    const auto out_frames = static_cast<std::size_t>(std::llround(ref_seconds * fps));
    if (out_frames < 2)
        throw av::Error(r.reference + ": the soundtrack is shorter than two frames of the motion");

    std::vector<std::string> warnings;
    if (beats.times.size() < 2)
        warnings.push_back(r.reference + ": no beats found; the duration is fitted only");

    // Whole cycles: the walk is first lengthened or shortened by whole cycles (the stretcher's
    // seams) to about the length at which its cadence meets the tempo, then its footfalls are
    // placed on the beats by a pinned map of bounded pace (every frame kept, resampled).
    // Doing the pace last is what keeps the footfalls on the beats: a cycle stretch to a
    // length that is no whole number of cycles spreads the remainder over its jumps, which
    // would move every later footfall off its beat again.
    long long cycle_frames_added = 0;
    std::vector<double> staged_falls = falls.times;
    bool cycles = false;
    if (!resample && !bm.placed) {
        const warp::BeatMap paced = warp::plan_beat_map(falls.times, beats.times, in_seconds, 0.0, 1.0);
        if (paced.placed) {
            const double cycle_seconds = 2.0 * paced.step_seconds;  // footfalls alternate feet
            const long long cycle = std::max<long long>(4, std::llround(cycle_seconds * fps));
            const long long in_frames = static_cast<long long>(in.raw.frames());
            // How many cycles: the count whose predicted footfalls (the input's, then one every
            // step) a pinned map places best. The stretch itself runs once, for the chosen count.
            const long long k0 = std::llround((ref_seconds / paced.pace - in_seconds) / cycle_seconds);
            long long k = k0;
            double best_score = std::numeric_limits<double>::infinity();
            for (long long kk = k0 - 1; kk <= k0 + 1; ++kk) {
                const long long frames = in_frames + kk * cycle;
                if (frames < cycle + 2) continue;
                const double seconds = static_cast<double>(frames) / fps;
                std::vector<double> predicted;
                for (double t : falls.times)
                    if (t < seconds) predicted.push_back(t);
                while (!predicted.empty() && predicted.back() + paced.step_seconds < seconds)
                    predicted.push_back(predicted.back() + paced.step_seconds);
                const warp::BeatMap trial =
                    warp::plan_beat_map(predicted, beats.times, seconds, ref_seconds, 1.0);
                if (!trial.placed) continue;
                std::vector<double> mapped;
                for (double t : predicted) mapped.push_back(trial.map.output_of_input(t));
                const double score = warp::mean_offset_to_beats(mapped, beats.times, trial.steps == 2);
                if (score < best_score) {
                    best_score = score;
                    k = kk;
                }
            }
            const long long staged_frames = std::max<long long>(cycle + 2, in_frames + k * cycle);
            // The walk with whole cycles added, beside the output as a hidden temporary (the
            // name AtomicFile's temporaries have), removed on every way out of this scope.
            const std::filesystem::path out_path(r.output);
            const std::string staged =
                (out_path.parent_path() /
                 ("." + out_path.filename().string() + ".tmp-beats-" + std::to_string(::getpid()) +
                  std::filesystem::path(r.input).extension().string()))
                    .string();
            struct Remove {
                std::string path;
                ~Remove() {
                    if (!path.empty()) std::filesystem::remove(path);
                }
            } remove_staged{staged};
            int rc = 0;
            if (staged_frames != in_frames) {
                StretchRequest s;
                s.threads = r.threads;
                s.input = r.input;
                s.output = staged;
                s.length = staged_frames;
                s.quiet = true;  // an intermediate step: only sync's own summary is printed
                rc = run_stretch_motion(s);
                if (rc != 0) return rc;
            } else {
                std::filesystem::copy_file(r.input, staged,
                                           std::filesystem::copy_options::overwrite_existing);
            }
            const av::MotionStream mid = av::read_motion(staged);
            const std::vector<double> mid_falls = footfalls_of(mid);
            const warp::BeatMap pinned =
                warp::plan_beat_map(mid_falls, beats.times, mid.raw.seconds(), ref_seconds, 1.0);
            StretchRequest s;
            s.threads = r.threads;
            s.input = staged;
            s.output = r.output;
            s.length = static_cast<long long>(out_frames);
            if (pinned.placed) {
                retime_motion_file(staged, r.output, pinned.map.inverse());
                bm = pinned;
            } else {
                // The cycled walk still fits no pinned map: the duration by whole cycles only.
                rc = run_stretch_motion(s);
                if (rc != 0) return rc;
                bm = paced;
                bm.placed = false;
                bm.why = pinned.why;
            }
            cycle_frames_added = staged_frames - in_frames;
            staged_falls = mid_falls;
            cycles = true;
        }
    }
    if (beats.times.size() >= 2 && !bm.placed) warnings.push_back("footfalls not placed on beats: " + bm.why);

    if (!cycles) {
        if (resample || bm.placed) {
            const warp::TimeMap map =
                bm.placed ? bm.map : warp::TimeMap::from_durations(in_seconds, ref_seconds);
            retime_motion_file(r.input, r.output, map.inverse());
        } else {
            StretchRequest s;
            s.threads = r.threads;
            s.output = r.output;
            s.length = static_cast<long long>(out_frames);
            s.input = r.input;
            const int rc = run_stretch_motion(s);
            if (rc != 0) return rc;
        }
    }

    const av::MotionStream out = av::read_motion(r.output);
    const std::vector<double> out_falls = footfalls_of(out);
    const bool half = bm.placed && bm.steps == 2;
    const double before = warp::mean_offset_to_beats(falls.times, beats.times, half);
    std::vector<double> fitted;
    for (double t : falls.times) fitted.push_back(t * factor);
    const double fit_only = warp::mean_offset_to_beats(fitted, beats.times, half);
    const double after = warp::mean_offset_to_beats(out_falls, beats.times, half);
    const double error_frames = static_cast<double>(out.raw.frames()) - ref_seconds * fps;

    if (!r.report.empty()) {
        nlohmann::json j;
        j["input"] = r.input;
        j["output"] = r.output;
        j["reference"] = r.reference;
        j["method"] = r.method;
        j["input_seconds"] = in_seconds;
        j["reference_seconds"] = ref_seconds;
        j["output_frames"] = out.raw.frames();
        j["output_seconds"] = out.raw.seconds();
        j["duration_error_frames"] = error_frames;
        j["bpm"] = beats.bpm;
        j["beat_period_seconds"] = beats.period_seconds;
        j["tempo_strength"] = beats.tempo_strength;
        j["beats"] = beats.times;
        j["footfalls_in"] = falls.times;
        j["footfalls_out"] = out_falls;
        j["placed"] = bm.placed;
        j["whole_cycles"] = !resample && (cycles || !bm.placed);
        j["cycle_frames_added"] = cycle_frames_added;
        j["footfalls_after_cycles"] = staged_falls;
        if (!bm.placed) j["not_placed_because"] = bm.why;
        j["steps_per_anchor"] = bm.steps;
        j["beats_per_anchor"] = bm.beats;
        j["step_seconds"] = bm.step_seconds;
        j["pace"] = bm.pace;
        nlohmann::json anchors = nlohmann::json::array();
        for (const auto& p : bm.anchors) anchors.push_back({p.input_seconds, p.output_seconds});
        j["anchors"] = anchors;
        j["mean_offset_ms"] = {{"input_as_is", nan_to_null(1000 * before)},
                               {"duration_fit_only", nan_to_null(1000 * fit_only)},
                               {"output", nan_to_null(1000 * after)}};
        j["warnings"] = warnings;
        j["timing_ms"] = clock.total_ms();
        av::write_text_file(r.report, j.dump(2) + "\n");
    }
    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    std::printf(
        "%s -> %s: %.3f s -> %.3f s to fit %s (%.3f s, %.1f BPM); %zu footfalls, %s; mean footfall-to-beat "
        "offset %.0f ms before (as is), %.0f ms after (a plain fit: %.0f ms); duration error %+.3f frames\n",
        r.input.c_str(), r.output.c_str(), in_seconds, out.raw.seconds(), r.reference.c_str(), ref_seconds,
        beats.bpm, falls.times.size(),
        bm.placed ? (std::to_string(bm.anchors.size()) + " anchored, " + std::to_string(bm.steps) + " step" +
                     (bm.steps > 1 ? "s" : "") + " per " + std::to_string(bm.beats) + " beat" +
                     (bm.beats > 1 ? "s" : "") + ", pace x" + format_number(bm.pace))
                        .c_str()
                  : "not placed",
        1000 * before, 1000 * after, 1000 * fit_only, error_frames);
    return 0;
}

}  // namespace tfwarp
