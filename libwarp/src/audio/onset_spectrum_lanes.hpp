#pragma once
// The onset detector's short-time band powers for frames of even length, several frames at a
// time through KissFFT's C++ real transform on float lanes (fft_lanes.hpp). One template for
// every lane width: onset.cpp instantiates it with four lanes (plain x86-64), and
// onset_spectrum_avx2.cpp with eight, compiled for AVX2 (it includes this file after its target
// pragma), for processors that have it. Each lane does the same float operations in the same
// order whatever the width, and AVX2 without FMA rounds each of them the same way, so both give
// the same bits. Everything here has internal linkage (an unnamed namespace): each file's
// instantiations are its own.
#include <algorithm>
#include <complex>
#include <cstddef>
#include <cstring>
#include <vector>

#include "audio/onset_spectrum.hpp"

namespace warp {

namespace {

// lanes[i] = {rows[i], rows[n + i], ..., rows[(W - 1) n + i]} for i < n: W rows of n floats, one
// per lane, transposed four rows by four columns at a time in registers.
template <class Lanes>
void interleave_rows(Lanes* lanes, const float* rows, std::size_t n) {
    constexpr int W = Lanes::kWidth;
    static_assert(W % 4 == 0, "rows go in four at a time");
    typedef float V __attribute__((vector_size(16)));
    const auto load = [](const float* p) {
        V v;
        std::memcpy(&v, p, sizeof v);
        return v;
    };
#if defined(__clang__)
#define WARP_SHUFFLE(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)
#else
    using Mask = int __attribute__((vector_size(16)));
#define WARP_SHUFFLE(a, b, i, j, k, l) __builtin_shuffle(a, b, Mask{i, j, k, l})
#endif
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        for (int g = 0; g < W / 4; ++g) {
            const float* r = rows + static_cast<std::size_t>(4 * g) * n + i;
            const V a = load(r), b = load(r + n), c = load(r + 2 * n), d = load(r + 3 * n);
            const V ab_lo = WARP_SHUFFLE(a, b, 0, 4, 1, 5), ab_hi = WARP_SHUFFLE(a, b, 2, 6, 3, 7);
            const V cd_lo = WARP_SHUFFLE(c, d, 0, 4, 1, 5), cd_hi = WARP_SHUFFLE(c, d, 2, 6, 3, 7);
            const V col[4] = {WARP_SHUFFLE(ab_lo, cd_lo, 0, 1, 4, 5), WARP_SHUFFLE(ab_lo, cd_lo, 2, 3, 6, 7),
                              WARP_SHUFFLE(ab_hi, cd_hi, 0, 1, 4, 5), WARP_SHUFFLE(ab_hi, cd_hi, 2, 3, 6, 7)};
            for (int j = 0; j < 4; ++j)
                std::memcpy(reinterpret_cast<char*>(&lanes[i + j].v) + 16 * g, &col[j], 16);
        }
    }
#undef WARP_SHUFFLE
    for (; i < n; ++i)
        for (int f = 0; f < W; ++f) lanes[i].v[f] = rows[static_cast<std::size_t>(f) * n + i];
}

// onset_band_powers_avx2's work on Lanes::kWidth lanes, through `Fft` (kissfft<Lanes> of
// frame_length / 2, made by the caller: it is the one class a build compiles differently).
template <class Lanes, class Fft>
void band_powers_in_lanes(float* power, const double* x, const double* window, std::size_t frames,
                          std::size_t frame_length, std::size_t hop, std::size_t bands,
                          std::size_t band_width, const Fft& fft) {
    constexpr std::size_t L = Lanes::kWidth;
    const std::size_t F = frame_length, half = F / 2, bins = half + 1;
    std::vector<Lanes> batch(F);
    std::vector<std::complex<Lanes>> z(half);
    // Each frame is windowed contiguously (a loop the compiler vectorises) into a row of its
    // own and the rows are then interleaved into the lanes: the same products and roundings
    // as gathering lane by lane, without F strided loads of L frames per batch. The last
    // batch is padded with silent lanes that are not kept.
    std::vector<float> rows(L * F);
    std::vector<Lanes> bin_powers(bins);
    for (std::size_t t0 = 0; t0 < frames; t0 += L) {
        const std::size_t count = std::min(L, frames - t0);
        for (std::size_t f = 0; f < count; ++f)
            onset_window_frame(&rows[f * F], window, x + (t0 + f) * hop, F);
        std::fill(rows.begin() + static_cast<long>(count * F), rows.end(), 0.0f);
        interleave_rows(batch.data(), rows.data(), F);
        fft.transform_real(batch.data(), z.data());
        // Bin k's power for k < bins: transform_real keeps bin F/2 (real) in bin 0's imaginary part.
        bin_powers[0] = z[0].real().v * z[0].real().v;
        for (std::size_t k = 1; k < half; ++k)
            bin_powers[k] = z[k].real().v * z[k].real().v + z[k].imag().v * z[k].imag().v;
        bin_powers[half] = z[0].imag().v * z[0].imag().v;
        for (std::size_t b = 0, k = 0; b < bands; ++b) {
            typename Lanes::Vector sum{};
            for (const std::size_t end = std::min(bins, k + band_width); k < end; ++k) sum += bin_powers[k].v;
            for (std::size_t f = 0; f < count; ++f) power[(t0 + f) * bands + b] = sum[f];
        }
    }
}

}  // namespace

}  // namespace warp
