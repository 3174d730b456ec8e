// The onset detector's band powers on eight lanes, KissFFT's transform compiled for AVX2 (one
// register per eight-lane value; on plain x86-64 eight lanes take two and gain nothing), chosen
// at run time where the processor has AVX2. Same bits as the four-lane path
// (onset_spectrum_lanes.hpp). GCC on x86-64 only; a build for AVX2 throughout (-mavx2) skips it
// and runs four lanes.
//
// How the AVX2 code is kept to this path: every standard header but <complex> and every
// declaration another file shares is included before the target pragma, so those functions
// are compiled for plain x86-64 and are the same in every file; only what is defined after it
// (kissfft.hh's class, std::complex, the lanes, the batch template and this file's function)
// is compiled for AVX2, and the eight-lane type carries a tag from an unnamed namespace, so
// every instantiation made here is local to this file: no other file can be linked to one of
// them. AVX2 without FMA: a multiply and an add stay two roundings.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <sstream>  // what <complex> includes, here for plain x86-64
#include <type_traits>
#include <utility>
#include <vector>

#include "audio/onset_spectrum.hpp"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
#define WARP_ONSET_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
// std::complex's operators after the pragma, so that those on eight lanes are AVX2 code too
// (compiled for plain x86-64 they were out-of-line calls passing 32-byte values through memory).
// This file uses no other std::complex, and tests/avx2_code_is_local.sh checks that every
// function it exports is free of AVX instructions.
#include <complex>
#include <kissfft/kissfft.hh>

#include "audio/onset_spectrum_lanes.hpp"
#include "core/fft_lanes.hpp"

namespace warp {
namespace {

struct Avx2Lanes;
using Lanes8 = FloatLanesOf<8, Avx2Lanes>;

void band_powers_avx2(float* power, const double* x, const double* window, std::size_t frames,
                      std::size_t frame_length, std::size_t hop, std::size_t bands, std::size_t band_width) {
    const kissfft<Lanes8> fft(frame_length / 2, false);
    band_powers_in_lanes<Lanes8>(power, x, window, frames, frame_length, hop, bands, band_width, fft);
}

}  // namespace
}  // namespace warp
#pragma GCC pop_options
#endif

namespace warp {

bool onset_band_powers_avx2(float* power, const double* x, const double* window, std::size_t frames,
                            std::size_t frame_length, std::size_t hop, std::size_t bands,
                            std::size_t band_width) {
#ifdef WARP_ONSET_AVX2
    static const bool available = __builtin_cpu_supports("avx2");
    if (!available) return false;
    band_powers_avx2(power, x, window, frames, frame_length, hop, bands, band_width);
    return true;
#else
    (void)power, (void)x, (void)window, (void)frames, (void)frame_length, (void)hop, (void)bands,
        (void)band_width;
    return false;
#endif
}

}  // namespace warp
