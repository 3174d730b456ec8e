#pragma once
// Beats of a soundtrack (`sync --beats`), after Ellis, "Beat tracking by dynamic
// programming" (J. New Music Research 36(1), 2007): an onset-strength envelope (positive
// log-mel flux), the tempo as the strongest autocorrelation lag weighted by a log-Gaussian
// tempo prior, then the beat times as the path through the envelope that best trades onset
// strength against spacing close to that period.
#include <cstddef>
#include <vector>

#include "warp/features.hpp"
#include "warp/track.hpp"

namespace warp {

struct BeatParams {
    double hop_seconds = 0.005;  // onset envelope rate
    double min_bpm = 50.0, max_bpm = 220.0;
    double prior_bpm = 120.0;    // centre of the tempo prior (Ellis: 120)
    double prior_octaves = 1.0;  // its width, in octaves
    double tightness = 100.0;    // Ellis's alpha: how strictly beats keep the period
};

struct Beats {
    double period_seconds = 0.0;  // 0 when no tempo was found
    double bpm = 0.0;
    std::vector<double> times;    // seconds, increasing
    double tempo_strength = 0.0;  // normalised autocorrelation at the period, 0 .. 1
};

// The log-mel frames the onset envelope is made of (every hop_seconds, 32 ms windows, not
// normalised): for compute_features, or a FeatureStream over a soundtrack too long to hold.
FeatureParams onset_feature_params(double hop_seconds);

// Positive spectral flux of those log-mel bands (mono mix), mean removed by a one-second moving
// average and scaled to unit deviation. Empty for an empty track.
std::vector<double> onset_strength(const FeatureFrames& frames);
std::vector<double> onset_strength(const Track& audio, double hop_seconds);

// Empty times (period 0) when the track has no periodic onsets. `frames` are the soundtrack's
// onset_feature_params(params.hop_seconds) frames.
Beats track_beats(const FeatureFrames& frames, const BeatParams& params = {});
Beats track_beats(const Track& audio, const BeatParams& params = {});

}  // namespace warp
