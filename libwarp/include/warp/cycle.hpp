#pragma once
// Fundamental cycle by windowed circular autocorrelation (design §5):
// rho(i) = sum_t w x(t) . w x((t + i) mod N), mean removed, Hann window, by zero-padded FFT;
// the cycle is the lag of the highest maximum after rho(0) within [min, max], refined by
// parabolic interpolation, with confidence = normalised rho at that lag.
#include <cstddef>
#include <vector>

#include "warp/track.hpp"

namespace warp {

struct CycleParams {
    double min_seconds = 0.25;  // plausible range (motion: about 0.25 - 2.5 s)
    double max_seconds = 2.5;
    double min_confidence = 0.4;  // below this: "no clear cycle"
};

struct Cycle {
    bool found = false;
    double frames = 0.0;  // sub-sample lag of the cycle
    double seconds = 0.0;
    double confidence = 0.0;  // normalised autocorrelation at the lag, in [-1, 1]
    bool closing = false;     // found by detect_closing_cycle (the clip holds less than two cycles)
};

// Normalised autocorrelation rho(i) / rho(0) for i = 0 .. n-1 of one curve (rho(0) = 1;
// all zeros for a constant curve).
std::vector<double> autocorrelation(const float* x, std::size_t n);

Cycle detect_cycle(const float* x, std::size_t n, double rate, const CycleParams& params = {});

// The confidence detect_cycle would give a cycle of `lag` frames (sub-frame: interpolated
// linearly): how far the curve supports a period it did not pick itself. 0 for a constant
// curve or a lag the clip cannot measure.
double confidence_at_lag(const float* x, std::size_t n, double lag);

// A group of curves shares one window: the largest cycle among its members that found one.
Cycle detect_group_cycle(const Track& track, const std::vector<std::size_t>& channels,
                         const CycleParams& params = {});

// A clip too short for the autocorrelation, which needs two cycles of a lag to measure it (a lab
// clip of one gait cycle holds about 1.05): the lag P beyond half the clip where the curves come
// back to themselves, pose and velocity. Each curve c is divided by scale[c]; for each lag P in
// (n/2, min(max_seconds x rate, n - 3)] and at least min_seconds, over the frames both ends have,
// confidence(P) = 1 - (E|x(t+P) - x(t)|^2 / 2 var(x) + E|v(t+P) - v(t)|^2 / 2 var(v)) / 2
// (v the frame-to-frame velocity; the autocorrelation's normalisation, on pose and velocity
// alike), at lags whose compared frames move at least a quarter as fast as the clip on average
// (a clip starting and ending at rest is not a cycle). The cycle is the best local maximum,
// refined by parabolic interpolation; found when its confidence reaches min_confidence. Empty lag range (a
// clip holding two of the longest cycles searched): not found.
Cycle detect_closing_cycle(const Track& track, const std::vector<std::size_t>& channels,
                           const std::vector<double>& scale, const CycleParams& params = {});

}  // namespace warp
