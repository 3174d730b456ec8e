#pragma once
// The settings of the onset detector (audio/onset.hpp), part of the audio analysis' settings.
#include <cstddef>

namespace warp {

struct OnsetParams {
    std::size_t frame = 512;        // STFT frame (samples), Hann window
    std::size_t hop = 256;          // samples between frames
    double floor_db = 70.0;         // bins are floored this far below the loudest frame's mean bin
    double threshold_db = 6.0;      // flux above the local median that makes an onset
    double median_seconds = 0.06;   // half-width of the running median
    double min_gap_seconds = 0.03;  // two onsets closer than this are one
};

}  // namespace warp
