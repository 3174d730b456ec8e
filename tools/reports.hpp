#pragma once
// The JSON reports of the audio commands (stretch --report, sync --report, align --report,
// info --json, cycle --json): one plain struct per report, its members named as the JSON keys.
// An empty std::optional member is left out of the report (tools/report_json.hpp).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_optional.hpp"
#include "motion_retime.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/dtw.hpp"
#include "warp/time_map.hpp"

namespace tfwarp {

using SecondsPair = std::array<double, 2>;  // [a, b]: a time map point, a range, a curve sample

// The points of `map` as [input_s, output_s] pairs.
inline std::vector<SecondsPair> map_points_of(const warp::TimeMap& map) {
    std::vector<SecondsPair> points;
    for (const warp::TimePoint& p : map.points()) points.push_back({p.input_seconds, p.output_seconds});
    return points;
}

// tfwarp info IN --json, audio.
struct AudioInfoReport {
    std::string input;
    std::string kind = "audio";
    double duration_seconds = 0.0;
    std::size_t frames = 0;
    double rate = 0.0;
    std::size_t channels = 0;
    std::string format;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AudioInfoReport, input, kind, duration_seconds, frames, rate, channels,
                                   format)

// tfwarp cycle IN --json, audio.
struct AudioCycleReport {
    std::string input;
    bool found = false;
    double cycle_samples = 0.0;
    double cycle_seconds = 0.0;
    double confidence = 0.0;
    double rate = 0.0;
    SecondsPair search_seconds{};  // [min, max] searched
    // Not found in the range because a clearly stronger repetition lies beyond it: that one.
    std::optional<double> beyond_seconds, beyond_confidence;
    // A long input is analysed in its first seconds only: how many.
    std::optional<double> analysed_seconds;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AudioCycleReport, input, found, cycle_samples, cycle_seconds, confidence,
                                   rate, search_seconds, beyond_seconds, beyond_confidence, analysed_seconds)

// Milliseconds per phase of `stretch` on audio.
struct StretchTiming {
    double read = 0.0, analyse = 0.0, plan = 0.0, warp = 0.0, write = 0.0, total = 0.0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(StretchTiming, read, analyse, plan, warp, write, total)

// tfwarp stretch --report, audio: the stretcher's counts (sections, windows, jumps) and the
// files' facts.
struct AudioStretchReport : warp::StretchStats {
    std::string input, output;
    std::size_t input_frames = 0;
    double input_seconds = 0.0;
    std::size_t output_frames = 0;
    double output_seconds = 0.0;
    double ratio = 0.0;  // output_seconds / input_seconds
    double rate = 0.0;
    std::size_t channels = 0;
    std::string input_format, output_format;
    std::string window_mode;  // "fixed" or "adaptive"
    unsigned threads = 0;
    std::size_t clipped_samples = 0;
    StretchTiming timing_ms;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AudioStretchReport, input, output, input_frames, input_seconds,
                                   output_frames, output_seconds, ratio, rate, channels, input_format,
                                   output_format, window_mode, threads, clipped_samples, sections,
                                   input_windows, output_windows, jumps, timing_ms)

// tfwarp sync --report (audio, and motion without --beats).
struct SyncReport {
    std::string input, output, reference;
    std::string reference_kind;           // "audio", "motion", "media"
    std::string reference_duration_from;  // how the reference's duration was chosen
    double reference_seconds = 0.0;
    std::optional<long long> reference_frames;  // where the exact count is known
    std::optional<double> reference_rate;       // samples or frames per second, where known
    double input_seconds = 0.0;
    std::size_t input_frames = 0;
    double rate = 0.0;
    double factor = 0.0;
    std::string method;
    std::size_t output_frames = 0;
    double output_seconds = 0.0;
    std::optional<double> duration_error_samples;  // audio
    std::optional<double> duration_error_frames;   // motion
    double duration_error_seconds = 0.0;
    bool exact = false;
    std::string duration_note;
    std::optional<std::size_t> jumps;                    // audio with --method lct
    std::optional<std::string> markers;                  // the --markers file
    std::optional<std::vector<SecondsPair>> map_points;  // with --markers: [input_s, output_s]
    double timing_ms = 0.0;                              // the whole run
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SyncReport, input, output, reference, reference_kind,
                                   reference_duration_from, reference_seconds, reference_frames,
                                   reference_rate, input_seconds, input_frames, rate, factor, method,
                                   output_frames, output_seconds, duration_error_samples,
                                   duration_error_frames, duration_error_seconds, exact, duration_note, jumps,
                                   markers, map_points, timing_ms)

// One segment of the alignment, and whether align warns about it.
struct AlignSegmentReport : warp::AlignmentSegment {
    bool poor = false;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AlignSegmentReport, dub_begin, dub_end, guide_begin, guide_end,
                                   speech_fraction, confidence, offset_ms, residual_ms, entry_rate, poor)

// The motion track align retimed (--retime-motion): its files and frame counts.
struct RetimeMotionReport : RetimeResult {
    std::string input, output;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RetimeMotionReport, input, output, input_frames, output_frames, rate)

// Milliseconds per phase of `align`.
struct AlignTiming {
    double read = 0.0, features = 0.0, dtw = 0.0, warp = 0.0, write = 0.0, total = 0.0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AlignTiming, read, features, dtw, warp, write, total)

// tfwarp align --report. The alignment's members are absent with --map-in; what describes the
// output is absent when the dub did not match and nothing was written.
struct AlignReport {
    std::string guide, dub, output;
    double guide_seconds = 0.0, dub_seconds = 0.0;
    double guide_rate = 0.0, dub_rate = 0.0;
    std::optional<std::string> map_in;
    // The alignment:
    std::optional<double> confidence;
    std::optional<std::vector<AlignSegmentReport>> segments;
    std::optional<std::vector<SecondsPair>> offset_curve_ms;  // [dub_s, guide - dub ms] every 0.1 s
    std::optional<double> max_shift_seconds;
    std::optional<double> max_rate;
    std::optional<std::vector<SecondsPair>> protect;  // [begin_s, end_s] of the dub
    // The map applied, and what was said about it:
    std::vector<SecondsPair> map_points;  // [dub_s, guide_s]
    std::vector<std::string> warnings;
    bool written = false;
    // The output:
    std::optional<std::size_t> output_frames;
    std::optional<double> output_seconds;
    std::optional<double> duration_error_samples;
    std::optional<std::size_t> clipped_samples;
    std::optional<std::size_t> jumps;
    std::optional<std::size_t> sections;
    std::optional<RetimeMotionReport> retime_motion;
    std::optional<AlignTiming> timing_ms;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AlignReport, guide, dub, output, guide_seconds, dub_seconds, guide_rate,
                                   dub_rate, map_in, confidence, segments, offset_curve_ms, max_shift_seconds,
                                   max_rate, protect, map_points, warnings, written, output_frames,
                                   output_seconds, duration_error_samples, clipped_samples, jumps, sections,
                                   retime_motion, timing_ms)

}  // namespace tfwarp
