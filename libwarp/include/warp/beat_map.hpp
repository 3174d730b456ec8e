#pragma once
// A time map that puts a motion's footfalls on a soundtrack's beats (`sync --beats`).
//
// Every `steps` footfalls are anchored to every `beats` beats, (steps, beats) one of (1, 1),
// (2, 1) or (1, 2), whichever asks the smallest change of pace; between anchors the map is
// linear, so the motion's pace changes by the local rate. The pace is the map's rate relative
// to `base_rate` (1 when the motion keeps its cadence and the duration is fitted afterwards by
// whole cycles; the overall duration ratio when the map itself fits the duration). The pairing's
// nominal pace must lie within [base/max_pace, base*max_pace] (of the three pairings one always
// lies within a factor sqrt 2), and every local rate within max_local of the nominal pace or
// of the base rate (between the two: anything), or of the pace of the tempo around its beat (the
// median of the beat intervals near it: after a tempo change the walk follows the new tempo), and
// within that range too: where the beats ask more (a stop, a beat the tracker missed), the chain
// of anchors ends there and the rest follows at the last pace.
#include <cstddef>
#include <string>
#include <vector>

#include "warp/time_map.hpp"

namespace warp {

struct BeatMapParams {
    double max_pace = 2.0;           // largest change of the nominal pace, either way
    double max_local = 1.25;         // largest local rate beyond the nominal pace or the base
    std::size_t max_lead_steps = 4;  // the first anchor is one of the first footfalls
};

struct BeatMap {
    bool placed = false;
    std::string why;            // when not placed: what the tempo did not allow
    std::string choice;         // the pairing chosen and the others' paces
    std::string uneven;         // placed one step per beat(s), but the feet's steps differ too much for both
    int steps = 1, beats = 1;   // footfalls per anchor, beats per anchor
    double step_seconds = 0.0;  // median footfall spacing of the input
    double beat_seconds = 0.0;  // median beat spacing
    double pace = 1.0;          // nominal rate: beats x beat / (steps x step)
    std::vector<TimePoint> anchors;                   // footfall (input s) -> beat (output s)
    TimeMap map = TimeMap::from_durations(1.0, 1.0);  // input s -> output s
};

// footfalls: input seconds, increasing; beat_times: output seconds, increasing. output_seconds
// > 0 pins the input's end there (the map fits the duration itself); 0 lets the map end where
// the last pace takes it. Not placed (map = the plain fit) when there are fewer than two
// footfalls or beats or no pairing fits the pace range.
BeatMap plan_beat_map(const std::vector<double>& footfalls, const std::vector<double>& beat_times,
                      double input_seconds, double output_seconds, double base_rate,
                      const BeatMapParams& params = {});

// Mean |t - nearest beat| over the times within [first beat - half a period, last beat + half
// a period]; with subdivide, the midpoints between beats count as beats too. NaN when none.
double mean_offset_to_beats(const std::vector<double>& times, const std::vector<double>& beat_times,
                            bool subdivide = false);

}  // namespace warp
