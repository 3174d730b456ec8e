// sync --beats (issue 5): footfalls onto beats by a map of bounded pace change, then the
// duration by whole cycles (lct) or by the map itself (resample).
#include "sync_beats.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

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
    if (in.skeleton.joints.empty()) throw av::Error(r.input + ": --beats needs a skeleton (BVH) to find footfalls");
    const double fps = in.raw.rate, in_seconds = in.raw.seconds();
    const SyncAudio music = read_sync_audio(r.reference, "soundtrack");
    const double ref_seconds = music.track.seconds();
    const double factor = ref_seconds / in_seconds;
    if (!(factor >= 0.25 && factor <= 4.0))
        throw av::Error("fitting " + r.input + " (" + format_number(in_seconds) + " s) to " + r.reference + " (" +
                        format_number(ref_seconds) + " s) needs a factor " + format_number(factor) +
                        ", outside the supported 0.25 .. 4");

    const warp::Beats beats = warp::track_beats(music.track);
    const warp::Footfalls falls = warp::detect_footfalls(in.skeleton, in.raw);
    const bool resample = r.method == "resample";
    // resample: the map fits the duration itself, its pace measured against the factor. lct:
    // the same pinned map when its pace stays within range of the motion's own cadence (every
    // frame kept, no seam); otherwise the cadence is kept near 1, the footfalls anchored, and
    // the duration fitted afterwards by whole cycles.
    warp::BeatMap bm = warp::plan_beat_map(falls.times, beats.times, in_seconds, ref_seconds, resample ? factor : 1.0);
    bool cycles = false;
    if (!resample && !bm.placed) {
        warp::BeatMap paced = warp::plan_beat_map(falls.times, beats.times, in_seconds, 0.0, 1.0);
        if (paced.placed) {
            bm = paced;
            cycles = true;
        }
    }
    const auto out_frames = static_cast<std::size_t>(std::llround(ref_seconds * fps));
    if (out_frames < 2) throw av::Error(r.reference + ": the soundtrack is shorter than two frames of the motion");

    std::vector<std::string> warnings;
    if (beats.times.size() < 2) warnings.push_back(r.reference + ": no beats found; the duration is fitted only");
    else if (!bm.placed) warnings.push_back("footfalls not placed on beats: " + bm.why);

    if (resample || (bm.placed && !cycles)) {
        const warp::TimeMap map = bm.placed ? bm.map : warp::TimeMap::from_durations(in_seconds, ref_seconds);
        retime_motion_file(r.input, r.output, map.inverse());
    } else {
        std::string staged;
        StretchRequest s;
        s.output = r.output;
        s.length = static_cast<long long>(out_frames);
        s.input = r.input;
        if (bm.placed) {
            // The pace change first (every frame kept, resampled by the map), then the duration by
            // whole cycles: a repeated or dropped cycle moves later footfalls by two steps, which
            // the anchoring made a whole number of beats.
            staged = r.output + ".beats-paced" + std::filesystem::path(r.input).extension().string();
            retime_motion_file(r.input, staged, bm.map.inverse());
            s.input = staged;
        }
        int rc = 0;
        try {
            rc = run_stretch_motion(s);
        } catch (...) {
            if (!staged.empty()) std::filesystem::remove(staged);
            throw;
        }
        if (!staged.empty()) std::filesystem::remove(staged);
        if (rc != 0) return rc;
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
    std::printf("%s -> %s: %.3f s -> %.3f s to fit %s (%.3f s, %.1f BPM); %zu footfalls, %s; mean footfall-to-beat "
                "offset %.0f ms before (as is), %.0f ms after (a plain fit: %.0f ms); duration error %+.3f frames\n",
                r.input.c_str(), r.output.c_str(), in_seconds, out.raw.seconds(), r.reference.c_str(), ref_seconds,
                beats.bpm, falls.times.size(),
                bm.placed ? (std::to_string(bm.anchors.size()) + " anchored, " + std::to_string(bm.steps) + " step" +
                             (bm.steps > 1 ? "s" : "") + " per " + std::to_string(bm.beats) + " beat" +
                             (bm.beats > 1 ? "s" : "") + ", pace x" + format_number(bm.pace)).c_str()
                          : "not placed",
                1000 * before, 1000 * after, 1000 * fit_only, error_frames);
    return 0;
}

}  // namespace tfwarp
