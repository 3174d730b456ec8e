#pragma once
// How `sync --beats` fits a motion to a soundtrack: its footfalls placed on the beats by a map of
// bounded pace change (warp/beat_map.hpp), its duration fitted by whole cycles (lct) or by the
// map itself (resample).
//
// Whole cycles: when the map that fits the duration asks too much pace change, the walk is first
// lengthened or shortened by whole cycles (the stretcher's seams) to about the length at which
// its cadence meets the tempo, then its footfalls are placed on the beats by a pinned map of
// bounded pace (every frame kept, resampled). Doing the pace last keeps the footfalls on the
// beats: a cycle stretch to a length that is no whole number of cycles spreads the remainder
// over its jumps, which would move every later footfall off its beat again.
#include <cstddef>
#include <string>
#include <vector>

#include "warp/beat_map.hpp"

namespace warp {

struct FootfallSyncParams {
    double input_seconds = 0.0;      // the motion's duration
    double reference_seconds = 0.0;  // the soundtrack's
    double rate = 0.0;               // the motion's frames per second
    std::size_t input_frames = 0;
    bool resample = false;  // the map fits the duration itself (no whole cycles)
    // The cycle whole cycles repeat (the stretcher's, in frames): its half is the step the added
    // cycles bring, which two of the input's steps may not match (a clip of one cycle, a start
    // from standing). 0: two of the input's steps.
    double cycle_frames = 0.0;
};

struct FootfallSyncPlan {
    // The map that fits the duration with the footfalls on the beats; its pace is measured
    // against the duration ratio (resample) or the motion's own cadence (lct).
    BeatMap map;
    // lct, the map above not placed, and a map of the motion's own cadence placed: the walk
    // takes whole cycles first, to staged_frames frames, and is then placed by a pinned map.
    bool whole_cycles_first = false;
    BeatMap paced;                // the cadence's map (whole_cycles_first)
    long long staged_frames = 0;  // the walk's length after the whole cycles
    // Not empty when the motion has too few footfalls to measure both feet's steps (fewer than
    // three): the placement then rests on the steps whole cycles repeat, not on the capture's.
    std::string too_short;
};

// footfalls: input seconds, increasing; beat_times: soundtrack seconds, increasing.
FootfallSyncPlan plan_footfall_sync(const std::vector<double>& footfalls,
                                    const std::vector<double>& beat_times, const FootfallSyncParams& params);

// The mean footfall-to-beat offsets a sync report gives (seconds; NaN when none count).
struct FootfallOffsets {
    double input_as_is = 0.0, duration_fit_only = 0.0, output = 0.0;
};
// input, output: footfalls before and after; factor: the plain duration fit; subdivide: the
// beats' midpoints count (two footfalls a beat).
FootfallOffsets footfall_offsets(const std::vector<double>& input, const std::vector<double>& output,
                                 const std::vector<double>& beat_times, double factor, bool subdivide);

}  // namespace warp
