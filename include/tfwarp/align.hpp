#pragma once
// A dub aligned to a guide recording, as `tfwarp align` does it: spectral features of both, a
// banded dynamic time warping path, smoothed into a monotone map from dub seconds to guide
// seconds, with how far to trust each segment of it. Stretching the dub by the map
// (StretchTarget::by_time_map of its points) makes it follow the guide's timing.
#include <string>
#include <utility>
#include <vector>

#include "tfwarp/audio.hpp"
#include "tfwarp/export.hpp"
#include "tfwarp/time_map.hpp"

namespace tfwarp {

struct AlignOptions {
    // 0: the command's default (`tfwarp align --help` shows it), which the engine may tune.
    double max_shift = 0.0;                          // seconds the timing may wander from the straight line
    double max_rate = 0.0;                           // local rate limit (> 1, <= 4)
    std::vector<std::pair<double, double>> protect;  // dub seconds (begin, end) kept at rate 1
};

struct AlignSegment {
    double dub_begin = 0.0, dub_end = 0.0;      // seconds
    double guide_begin = 0.0, guide_end = 0.0;  // where the map puts them
    double confidence = 0.0;                    // 0 .. 1
    double speech_fraction = 0.0;
    double offset_ms = 0.0;    // mean guide - dub time
    double residual_ms = 0.0;  // largest distance of the raw path from the map
    double entry_rate = 0.0;   // steepest map rate just before a word leaves a pause (0: none)
    // Too uncertain to trust, by the rule `tfwarp align` warns by; poor_reason says why.
    bool poor = false;
    std::string poor_reason;
};

struct Alignment {
    TimeMap map = TimeMap::from_durations(1.0, 1.0);  // dub seconds -> guide seconds
    double confidence = 0.0;
    std::vector<AlignSegment> segments;
};

// Throws Error for an empty or silent input, parameters out of range, or no path in the band.
TFWARP_API Alignment align(const Audio& guide, const Audio& dub, const AlignOptions& options = {});

}  // namespace tfwarp
