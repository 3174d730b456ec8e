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
    double min_seconds = 0.25;     // plausible range (motion: about 0.25 - 2.5 s)
    double max_seconds = 2.5;
    double min_confidence = 0.4;   // below this: "no clear cycle"
};

struct Cycle {
    bool found = false;
    double frames = 0.0;      // sub-sample lag of the cycle
    double seconds = 0.0;
    double confidence = 0.0;  // normalised autocorrelation at the lag, in [-1, 1]
};

// Normalised autocorrelation rho(i) / rho(0) for i = 0 .. n-1 of one curve (rho(0) = 1;
// all zeros for a constant curve).
std::vector<double> autocorrelation(const float* x, std::size_t n);

Cycle detect_cycle(const float* x, std::size_t n, double rate, const CycleParams& params = {});

// A group of curves shares one window: the largest cycle among its members that found one.
Cycle detect_group_cycle(const Track& track, const std::vector<std::size_t>& channels,
                         const CycleParams& params = {});

}  // namespace warp
