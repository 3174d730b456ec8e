#pragma once
// Dub-to-guide alignment (design §7): banded dynamic time warping of two feature sequences,
// the path smoothed into a monotone TimeMap (dub time -> guide time), and how much to trust it.
//
// The band follows the straight line from (0, 0) to (dub end, guide end): a dub read at an
// overall other pace stays inside it, and `max_shift_seconds` bounds how far the timing may
// wander from that line. The steps are (a, b) frame moves with 1 <= a, b <= 4 and
// 1/max_rate <= b/a <= max_rate, so in speech every local rate of the path, and of the
// smoothed map (a moving average of rate-bounded curves stays rate-bounded), lies in
// [1/max_rate, max_rate]. In a pause (a quiet run of the dub, or of the guide while one dub
// frame is held) the path may also take steps of up to 8 frames against 1: two readings'
// pauses differ far more than their words, and silence has nothing a steep rate could damage.
// A pause's path is straight between its ends and kept out of the smoothing, so the words on
// either side keep their onsets. Inside a protected region only (1, 1) steps are allowed, and
// the smoothing leaves it alone: its rate is exactly 1.
#include <cstddef>
#include <string>
#include <vector>

#include "warp/features.hpp"
#include "warp/time_map.hpp"

namespace warp {

struct TimeRange {
    double begin_seconds = 0.0;
    double end_seconds = 0.0;
};

struct DtwParams {
    double max_shift_seconds = 1.5;  // band half-width around the straight line
    double max_rate = 2.0;           // local rate limit in speech (> 1)
    // Moving-average width applied to the path: enough to even out its frame steps, little
    // enough to leave a word's onset where the path put it (bench/align_random.py preferred it
    // to 0.15 on both seeds; bench/align.py's map error rose a little, within its targets).
    double smooth_seconds = 0.10;
    std::vector<TimeRange> protect;  // dub seconds kept at rate 1
    double segment_seconds = 1.0;    // length of the quality segments (dub time)
    double speech_db = 35.0;         // frames quieter than (loudest - speech_db) are not speech
};

struct AlignmentSegment {
    double dub_begin = 0.0, dub_end = 0.0;      // seconds
    double guide_begin = 0.0, guide_end = 0.0;  // where the map puts them
    double speech_fraction = 0.0;               // share of frames with speech in dub or guide
    // 0 .. 1: how much better the matched guide frames fit than the typical frame in the
    // band (1 - path distance / median band distance, divided by what a clean match gets);
    // NaN-free: segments without speech get the value of the whole alignment and
    // speech_fraction 0.
    double confidence = 0.0;
    double offset_ms = 0.0;    // mean guide time - dub time over the segment
    double residual_ms = 0.0;  // largest |raw DTW path - smoothed map| in the segment
    // Steepest rate of the map over the 100 ms before a word starts in the segment (the dub
    // leaving a pause; 0: none starts). A pause crossed steeply into a word stretches the
    // word's quiet lead-in with it, and that is where the onsets come out worst.
    double entry_rate = 0.0;
};

struct Alignment {
    TimeMap map = TimeMap::from_durations(1.0, 1.0);  // dub seconds -> guide seconds
    double confidence = 0.0;                          // over all speech frames
    std::vector<AlignmentSegment> segments;
    std::vector<TimePoint> raw_path;  // DTW path, dub s -> guide s, per step
};

// Throws warp::Error when the inputs are empty, the parameters are out of range, the overall
// ratio of durations is beyond max_rate, or no path fits the band and protected regions
// (the message says which).
Alignment align_features(const FeatureFrames& guide, const FeatureFrames& dub, double guide_seconds,
                         double dub_seconds, const DtwParams& params = {});

// The frames of a path-derived map thinned to the points needed to follow it within
// `tolerance_seconds` (straight runs become one segment). Keeps the first and last points.
std::vector<TimePoint> thin_time_points(const std::vector<TimePoint>& points, double tolerance_seconds);

}  // namespace warp
