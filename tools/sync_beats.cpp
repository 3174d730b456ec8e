// sync --beats: the footfalls and beats found, the fit planned by warp::plan_footfall_sync, then
// the motion written by whole cycles (stretch) and a pinned map (retime), as the plan says.
#include "sync_beats.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/motion_clip.hpp"
#include "av/text_file.hpp"
#include "motion_commands.hpp"
#include "motion_report.hpp"
#include "motion_retime.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "warp/beats.hpp"
#include "warp/footfall_sync.hpp"
#include "warp/footfalls.hpp"
#include "warp/motion_stretcher.hpp"
#include "warp/stopwatch.hpp"

namespace tfwarp {
namespace {

std::vector<double> footfalls_of(const av::MotionClip& m) {
    return warp::detect_footfalls(m.skeleton, m.raw).times;
}

nlohmann::json nan_to_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The motion, its footfalls and the soundtrack's beats.
struct BeatsInputs {
    av::MotionClip motion;
    double in_seconds = 0, ref_seconds = 0, fps = 0, factor = 1, cycle_frames = 0;
    warp::Beats beats;
    warp::Footfalls falls;
};

BeatsInputs read_inputs(const SyncRequest& request) {
    if (!is_motion_path(request.input))
        throw av::Error("--beats places a motion's footfalls: IN must be .bvh");
    if (request.markers) throw av::Error("--beats and --markers both decide the timing: give one");
    if (is_motion_path(request.reference)) throw av::Error("--beats needs a soundtrack as REF, not motion");
    BeatsInputs in;
    in.motion = av::read_motion(request.input);
    if (in.motion.skeleton.joints.empty())
        throw av::Error(request.input + ": --beats needs a skeleton (BVH) to find footfalls");
    in.fps = in.motion.raw.rate;
    in.in_seconds = in.motion.raw.seconds();
    // The soundtrack read block by block into its onset frames (a long one is never whole).
    AudioFileInput music = open_sync_input(request.reference, "soundtrack");
    const av::AudioInfo& info = music.info();
    in.ref_seconds = static_cast<double>(info.frames) / info.rate;
    in.factor = in.ref_seconds / in.in_seconds;  // any: motion drops or repeats whole cycles
    const warp::BeatParams bp;
    in.beats = warp::track_beats(
        stream_features(music, "soundtrack", warp::onset_feature_params(bp.hop_seconds)), bp);
    in.falls = warp::detect_footfalls(in.motion.skeleton, in.motion.raw);
    const warp::MotionCycleSummary c =
        warp::MotionStretcher(in.motion.skeleton, in.motion.raw).find_cycles({}).cycle;
    in.cycle_frames = c.cycle_found ? c.cycle_frames : 0.0;  // what whole cycles repeat
    return in;
}

// What was done: the map the footfalls were placed by, and the whole cycles added first.
struct BeatsOutcome {
    warp::BeatMap map;
    bool cycles = false;
    long long cycle_frames_added = 0;
    std::vector<double> staged_falls;  // the footfalls after the whole cycles
};

void stretch_to_length(const SyncRequest& request, const std::string& input, const std::string& output,
                       long long frames, bool quiet) {
    StretchRequest s;
    s.threads = request.threads;
    s.input = input;
    s.output = output;
    s.length = frames;
    s.quiet = quiet;
    run_stretch_motion(s);
}

// The walk with whole cycles added, beside the output as a hidden temporary (the name
// AtomicFile's temporaries have).
std::string staged_path(const SyncRequest& request) {
    const std::filesystem::path out_path(request.output);
    return (out_path.parent_path() /
            ("." + out_path.filename().string() + ".tmp-beats-" + std::to_string(::getpid()) +
             std::filesystem::path(request.input).extension().string()))
        .string();
}

// Whole cycles first, then the footfalls pinned on the beats (or, when the cycled walk fits no
// pinned map, the duration by whole cycles only).
BeatsOutcome place_after_whole_cycles(const SyncRequest& request, const BeatsInputs& in,
                                      const warp::FootfallSyncPlan& plan, std::size_t out_frames) {
    struct Remove {  // removed on every way out of this scope
        std::string path;
        ~Remove() {
            if (!path.empty()) std::filesystem::remove(path);
        }
    } staged{staged_path(request)};
    const auto in_frames = static_cast<long long>(in.motion.raw.frames());
    if (plan.staged_frames != in_frames) {
        av::FileSet scratch;  // read back at once, not one of the command's outputs
        stretch_to_length(request, request.input, staged.path, plan.staged_frames,
                          true);  // only sync's summary
        scratch.commit();
    } else
        std::filesystem::copy_file(request.input, staged.path,
                                   std::filesystem::copy_options::overwrite_existing);
    const av::MotionClip mid = av::read_motion(staged.path);
    BeatsOutcome o;
    o.staged_falls = footfalls_of(mid);
    const warp::BeatMap pinned =
        warp::plan_beat_map(o.staged_falls, in.beats.times, mid.raw.seconds(), in.ref_seconds, 1.0);
    if (pinned.placed) {
        retime_motion_file(staged.path, request.output, pinned.map.inverse());
        o.map = pinned;
    } else {
        stretch_to_length(request, staged.path, request.output, static_cast<long long>(out_frames), false);
        o.map = plan.paced;
        o.map.placed = false;
        o.map.why = pinned.why;
    }
    o.cycle_frames_added = plan.staged_frames - in_frames;
    o.cycles = true;
    return o;
}

BeatsOutcome fit(const SyncRequest& request, const BeatsInputs& in, std::vector<std::string>& warnings) {
    const bool resample = request.method == "resample";
    const warp::FootfallSyncPlan plan = warp::plan_footfall_sync(
        in.falls.times, in.beats.times,
        {in.in_seconds, in.ref_seconds, in.fps, in.motion.raw.frames(), resample, in.cycle_frames});
    const auto out_frames = static_cast<std::size_t>(std::llround(in.ref_seconds * in.fps));
    if (out_frames < 2)
        throw av::Error(request.reference + ": the soundtrack is shorter than two frames of the motion");
    if (in.beats.times.size() < 2)
        warnings.push_back(request.reference + ": no beats found; the duration is fitted only");
    BeatsOutcome o;
    if (plan.whole_cycles_first) {
        o = place_after_whole_cycles(request, in, plan, out_frames);
    } else {
        o.map = plan.map;
        o.staged_falls = in.falls.times;
    }
    if (in.beats.times.size() >= 2 && !o.map.placed)
        warnings.push_back("footfalls not placed on beats: " + o.map.why);
    if (!plan.too_short.empty()) warnings.push_back(request.input + ": " + plan.too_short);
    if (o.map.placed && !o.map.uneven.empty()) warnings.push_back(request.input + ": " + o.map.uneven);
    if (o.cycles) return o;
    if (resample || o.map.placed) {
        const warp::TimeMap map =
            o.map.placed ? o.map.map : warp::TimeMap::from_durations(in.in_seconds, in.ref_seconds);
        retime_motion_file(request.input, request.output, map.inverse());
    } else {
        stretch_to_length(request, request.input, request.output, static_cast<long long>(out_frames), false);
    }
    return o;
}

SyncBeatsReport beats_report(const SyncRequest& request, const BeatsInputs& in, const BeatsOutcome& o,
                             const av::MotionClip& out, const std::vector<double>& out_falls,
                             const warp::FootfallOffsets& offsets) {
    const warp::BeatMap& bm = o.map;
    SyncBeatsReport j;
    j.input = request.input;
    j.output = request.output;
    j.reference = request.reference;
    j.method = request.method;
    j.input_seconds = in.in_seconds;
    j.reference_seconds = in.ref_seconds;
    j.output_frames = out.raw.frames();
    j.output_seconds = out.raw.seconds();
    j.duration_error_frames = static_cast<double>(out.raw.frames()) - in.ref_seconds * in.fps;
    j.bpm = in.beats.bpm;
    j.beat_period_seconds = in.beats.period_seconds;
    j.tempo_strength = in.beats.tempo_strength;
    j.beats = in.beats.times;
    j.footfalls_in = in.falls.times;
    j.footfalls_out = out_falls;
    j.placed = bm.placed;
    j.whole_cycles = request.method != "resample" && (o.cycles || !bm.placed);
    j.cycle_frames_added = o.cycle_frames_added;
    j.footfalls_after_cycles = o.staged_falls;
    j.not_placed_because = bm.why;
    j.steps_per_anchor = bm.steps;
    j.beats_per_anchor = bm.beats;
    j.step_seconds = bm.step_seconds;
    j.pace = bm.pace;
    j.pairing = bm.choice;
    for (const auto& p : bm.anchors) j.anchors.push_back({p.input_seconds, p.output_seconds});
    j.mean_offset_ms = {nan_to_null(1000 * offsets.input_as_is),
                        nan_to_null(1000 * offsets.duration_fit_only), nan_to_null(1000 * offsets.output)};
    return j;
}

void print_summary(const SyncRequest& request, const BeatsInputs& in, const warp::BeatMap& bm,
                   const av::MotionClip& out, const warp::FootfallOffsets& offsets) {
    const std::string placement =
        bm.placed ? std::to_string(bm.anchors.size()) + " anchored, " + std::to_string(bm.steps) + " step" +
                        (bm.steps > 1 ? "s" : "") + " per " + std::to_string(bm.beats) + " beat" +
                        (bm.beats > 1 ? "s" : "") + ", pace x" + format_number(bm.pace)
                  : "not placed";
    if (quiet()) return;
    if (bm.placed) std::printf("%s\n", bm.choice.c_str());
    std::printf(
        "%s -> %s: %.3f s -> %.3f s to fit %s (%.3f s, %.1f BPM); %zu footfalls, %s; mean footfall-to-beat "
        "offset %.0f ms before (as is), %.0f ms after (a plain fit: %.0f ms); duration error %+.3f frames\n",
        request.input.c_str(), request.output.c_str(), in.in_seconds, out.raw.seconds(),
        request.reference.c_str(), in.ref_seconds, in.beats.bpm, in.falls.times.size(), placement.c_str(),
        1000 * offsets.input_as_is, 1000 * offsets.output, 1000 * offsets.duration_fit_only,
        static_cast<double>(out.raw.frames()) - in.ref_seconds * in.fps);
}

}  // namespace

int run_sync_beats(const SyncRequest& request) {
    warp::Stopwatch clock;
    const BeatsInputs in = read_inputs(request);
    std::vector<std::string> warnings;
    const BeatsOutcome o = fit(request, in, warnings);
    // Not yet in place: the outputs are committed together, after the report.
    const av::MotionClip out = av::read_motion(av::finished_output_path(request.output));
    const std::vector<double> out_falls = footfalls_of(out);
    const warp::FootfallOffsets offsets = warp::footfall_offsets(in.falls.times, out_falls, in.beats.times,
                                                                 in.factor, o.map.placed && o.map.steps == 2);
    if (!request.report.empty()) {
        SyncBeatsReport report = beats_report(request, in, o, out, out_falls, offsets);
        report.warnings = warnings;
        report.timing_ms = clock.total_ms();
        nlohmann::json j = report;
        if (o.map.placed) j.erase("not_placed_because");
        av::write_text_file(request.report, j.dump(2) + "\n");
    }
    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    print_summary(request, in, o.map, out, offsets);
    return 0;
}

}  // namespace tfwarp
