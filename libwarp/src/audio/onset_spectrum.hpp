#pragma once
// The onset detector's short-time band powers (onset.cpp) in pieces that two files share: the
// windowing of a frame, and the eight-lane AVX2 path (onset_spectrum_avx2.cpp). The lanes'
// template itself is onset_spectrum_lanes.hpp.
#include <cstddef>

namespace warp {

// frame[i] = window[i] * x[i] rounded to float, for i < n (onset.cpp; compiled for plain x86-64
// and for AVX2, see warp/avx2_multiversion.hpp).
void onset_window_frame(float* frame, const double* window, const double* x, std::size_t n);

// power[t * bands + b] = the power of frame t (x[t * hop, t * hop + frame_length), Hann-
// windowed by `window`) summed over bins [b * band_width, (b + 1) * band_width), for t < frames,
// on eight lanes compiled for AVX2; false (nothing written) where this build or this processor
// has no AVX2. frame_length even.
bool onset_band_powers_avx2(float* power, const double* x, const double* window, std::size_t frames,
                            std::size_t frame_length, std::size_t hop, std::size_t bands,
                            std::size_t band_width);

}  // namespace warp
