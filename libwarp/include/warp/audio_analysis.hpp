#pragma once
// How an audio stream is cut into windows and how costly each window is to repeat or drop
// (design §4). One partition for all channels of the stream, computed from all of them.
//
// Adaptive mode: every boundary is placed where the signal best resembles itself one window
// later, and the window is the shortest such lag (about one pitch period), so repeating or
// dropping it is a jump of one period: the output never strays more than half a period from
// the map, and the join matches like with like. Where several notes sound at once, no short lag
// brings them all back; there lags up to loose_max_seconds are searched too, where they realign
// (fewer jumps, each with room for a long fold). Where nothing repeats (noise, silence) the
// windows are long and of varied length, so a repeated stretch of noise does not buzz.
// Windows near an onset (spectral flux) are protected: copied exactly once.
#include <cstddef>
#include <vector>

#include "warp/onset_params.hpp"
#include "warp/partition.hpp"
#include "warp/planner.hpp"
#include "warp/track.hpp"

namespace warp {

struct AudioAnalysisParams {
    double min_seconds = 0.001;        // shortest window (lag searched from here; short lags keep chirps) ...
    double max_seconds = 0.015;        // ... to here (covers pitches down to ~70 Hz)
    double clean_lag_seconds = 0.003;  // lags under this only where the match is near perfect ...
    double clean_lag_similarity = 0.9;    // ... (a clean chirp: shorter repeats step its frequency less)
    double short_lag_seconds = 0.004;     // lags under this only where the match is clean ...
    double short_lag_similarity = 0.8;    // ... (at least this similar): chirps, not drum decays
    double loose_similarity = 0.85;       // where the period matches less than this (several notes) ...
    double loose_max_seconds = 0.04;      // ... lags up to this are tried too
    double match_seconds = 0.006;         // half-width of the stretch compared at a boundary
    double periodic_similarity = 0.6;     // below this normalised correlation: noise-like
    double noise_min_seconds = 0.012;     // noise-like windows: lengths drawn in this range (short:
    double noise_max_seconds = 0.025;     // one repeat or drop moves the output off the map by at most
                                          // a window, so long noise windows stray far from the map)
    double noise_repeat_seconds = 0.055;  // repeated noise replays at least this much (no buzz)
    double jump_radius_seconds = 0.008;   // crossfade radius at each jump (longer keeps tones)
    double short_fold_max_cost = 0.02;    // a shorter one only where the join is this clean
                                          // (PlannerParams::short_fold_max_cost)
    double onset_guard_seconds = 0.012;   // protected beyond the crossfade on either side
    double recovery_seconds = 0.015;      // back on the map this soon after a protected stretch
    double choice_seconds =
        0.0025;  // a jump may move this far in time to a better join (more wobbles vibrato)
    double choice_wide_seconds = 0.008;  // ... or this far for a repeat where no window in that reach
    double choice_cheap_cost = 0.002;    // costs at most this (a chirp; a tone's windows all do)
    double due_drop_cost = 0.05;         // a drop due at a window this clean is made there
    double shift_seconds = 0.000272;     // landing: a jump's lag may move this far to its best fit
                                      // (12 samples at 44.1 kHz: the sub-sample landing does the fine fit, so
                                      // a longer reach only costs plan time)
    bool subsample_joins = true;  // jumps land between samples (PlannerParams::subsample_joins)
    OnsetParams onset;
    std::size_t fixed_window = 0;  // > 0: the paper's fixed windows of this many samples
    double radius_fraction = 0.5;  // fixed windows: radius = window * fraction / 2
    // Kept for callers of the first version; the adaptive search ignores it.
    double nominal_seconds = 0.020;
};

struct AudioAnalysis {
    Partition partition;
    std::vector<double> cost;         // one per window: 0 = repeat freely, >= 1 = never (onsets, edges)
    std::vector<std::size_t> onsets;  // detected onset samples (adaptive mode)
    PlannerParams planner;            // how plan_warp should join this stream's windows
};

AudioAnalysis analyse_audio(const Track& track, const AudioAnalysisParams& params = {});

}  // namespace warp
