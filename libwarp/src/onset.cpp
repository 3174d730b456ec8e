#include "warp/onset.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <kissfft/kiss_fft.h>

#include <kissfft/kissfft.hh>

#include "fft_lanes.hpp"
#include "warp/vector_clones.hpp"

namespace warp {

namespace {
constexpr double kPi = 3.14159265358979323846;

// kiss_fft_free is free() (KISS_FFT_FREE).
struct KissFree {
    void operator()(void* p) const { std::free(p); }
};

// The spectrum of one real frame of odd length through KissFFT's complex transform (zero
// imaginary part); even frames go four at a time through kissfft.hh's real transform.
class OddFrameSpectrum {
public:
    explicit OddFrameSpectrum(std::size_t n)
        : n_(n), cfg_(kiss_fft_alloc(static_cast<int>(n), 0, nullptr, nullptr)), in_(n), out_(n) {}
    // Bins 0 .. n/2 of frame[0 .. n).
    const kiss_fft_cpx* transform(const float* frame) {
        for (std::size_t i = 0; i < n_; ++i) in_[i] = {frame[i], 0.0f};
        kiss_fft(cfg_.get(), in_.data(), out_.data());
        return out_.data();
    }

private:
    std::size_t n_;
    std::unique_ptr<kiss_fft_state, KissFree> cfg_;
    std::vector<kiss_fft_cpx> in_, out_;
};

// frame[i] = window[i] * x[i] rounded to float, for i < n.
WARP_VECTOR_CLONES void window_frame(float* frame, const double* window, const double* x, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) frame[i] = static_cast<float>(window[i] * x[i]);
}

// lanes[i] = {rows[i], rows[n + i], rows[2n + i], rows[3n + i]} for i < n: FloatLanes::kWidth
// rows of n floats, one per lane, transposed four columns at a time in registers.
void interleave_lanes(FloatLanes* lanes, const float* rows, std::size_t n) {
    static_assert(FloatLanes::kWidth == 4, "one row per lane");
    using V = FloatLanes::Vector;
    const float *r0 = rows, *r1 = rows + n, *r2 = rows + 2 * n, *r3 = rows + 3 * n;
    const auto load = [](const float* p) { V v; std::memcpy(&v, p, sizeof v); return v; };
#if defined(__clang__)
#define WARP_SHUFFLE(a, b, i, j, k, l) __builtin_shufflevector(a, b, i, j, k, l)
#else
    using Mask = int __attribute__((vector_size(16)));
#define WARP_SHUFFLE(a, b, i, j, k, l) __builtin_shuffle(a, b, Mask{i, j, k, l})
#endif
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        const V a = load(r0 + i), b = load(r1 + i), c = load(r2 + i), d = load(r3 + i);
        const V ab_lo = WARP_SHUFFLE(a, b, 0, 4, 1, 5), ab_hi = WARP_SHUFFLE(a, b, 2, 6, 3, 7);
        const V cd_lo = WARP_SHUFFLE(c, d, 0, 4, 1, 5), cd_hi = WARP_SHUFFLE(c, d, 2, 6, 3, 7);
        lanes[i].v = WARP_SHUFFLE(ab_lo, cd_lo, 0, 1, 4, 5);
        lanes[i + 1].v = WARP_SHUFFLE(ab_lo, cd_lo, 2, 3, 6, 7);
        lanes[i + 2].v = WARP_SHUFFLE(ab_hi, cd_hi, 0, 1, 4, 5);
        lanes[i + 3].v = WARP_SHUFFLE(ab_hi, cd_hi, 2, 3, 6, 7);
    }
#undef WARP_SHUFFLE
    for (; i < n; ++i) lanes[i].v = V{r0[i], r1[i], r2[i], r3[i]};
}

}  // namespace

std::vector<std::size_t> detect_onsets(const double* x, std::size_t n, double rate,
                                       const OnsetParams& params) {
    std::vector<std::size_t> onsets;
    const std::size_t F = params.frame, H = params.hop;
    if (n < F + H || F < 8 || H == 0) return onsets;
    const std::size_t frames = 1 + (n - F) / H, bins = F / 2 + 1;

    std::vector<double> window(F);
    for (std::size_t i = 0; i < F; ++i) window[i] = 0.5 - 0.5 * std::cos(2 * kPi * (i + 0.5) / F);
    // Bins are summed into bands of kBand before the logarithm: the flux of a broadband onset
    // is the same, and 8x fewer logarithms keep the detector cheap.
    constexpr std::size_t kBand = 8;
    const std::size_t bands = (bins + kBand - 1) / kBand;
    std::vector<float> power(frames * bands, 0.0f);
    if (F % 2 == 0) {
        // Four frames at a time through KissFFT's C++ real transform, frame f in lane f (the
        // last batch padded with silent lanes that are not kept).
        constexpr std::size_t L = FloatLanes::kWidth;
        const std::size_t half = F / 2;
        kissfft<FloatLanes> fft(half, false);
        std::vector<FloatLanes> batch(F);
        std::vector<std::complex<FloatLanes>> z(half);
        // Each frame is windowed contiguously (a loop the compiler vectorises) into a row of its
        // own and the rows are then interleaved into the lanes: the same products and roundings
        // as gathering lane by lane, without F strided loads of L frames per batch.
        std::vector<float> rows(L * F);
        std::vector<FloatLanes> bin_powers(bins);
        for (std::size_t t0 = 0; t0 < frames; t0 += L) {
            const std::size_t count = std::min(L, frames - t0);
            for (std::size_t f = 0; f < count; ++f) window_frame(&rows[f * F], window.data(), x + (t0 + f) * H, F);
            std::fill(rows.begin() + static_cast<long>(count * F), rows.end(), 0.0f);
            interleave_lanes(batch.data(), rows.data(), F);
            fft.transform_real(batch.data(), z.data());
            // Bin k's power for k < bins: transform_real keeps bin F/2 (real) in bin 0's imaginary part.
            bin_powers[0] = z[0].real().v * z[0].real().v;
            for (std::size_t k = 1; k < half; ++k)
                bin_powers[k] = z[k].real().v * z[k].real().v + z[k].imag().v * z[k].imag().v;
            bin_powers[half] = z[0].imag().v * z[0].imag().v;
            for (std::size_t b = 0, k = 0; b < bands; ++b) {
                FloatLanes::Vector sum{};
                for (const std::size_t end = std::min(bins, k + kBand); k < end; ++k) sum += bin_powers[k].v;
                for (std::size_t f = 0; f < count; ++f) power[(t0 + f) * bands + b] = sum[f];
            }
        }
    } else {
        // An odd frame: KissFFT's complex transform, frame by frame.
        OddFrameSpectrum fft(F);
        std::vector<float> frame(F);
        for (std::size_t t = 0; t < frames; ++t) {
            window_frame(frame.data(), window.data(), x + t * H, F);
            const kiss_fft_cpx* z = fft.transform(frame.data());
            float* p = power.data() + t * bands;
            for (std::size_t b = 0, k = 0; b < bands; ++b) {
                float sum = 0.0f;
                for (const std::size_t end = std::min(bins, k + kBand); k < end; ++k) sum += z[k].r * z[k].r + z[k].i * z[k].i;
                p[b] = sum;
            }
        }
    }
    double loudest = 0.0;
    for (std::size_t t = 0; t < frames; ++t) {
        double s = 0.0;
        for (std::size_t k = 0; k < bands; ++k) s += power[t * bands + k];
        loudest = std::max(loudest, s / static_cast<double>(bands));
    }
    if (loudest <= 0.0) return onsets;
    const float floor = static_cast<float>(loudest * std::pow(10.0, -params.floor_db / 10.0));
    for (float& p : power) p = 10.0f * std::log10(std::max(p, floor));

    std::vector<double> flux(frames, 0.0);
    std::vector<float> rise(bands);
    for (std::size_t t = 1; t < frames; ++t) {
        // The rises (falls count 0) as a select, not a branch: which bands rise is random.
        const float* now = &power[t * bands];
        const float* before = &power[(t - 1) * bands];
        for (std::size_t k = 0; k < bands; ++k) {
            const float d = now[k] - before[k];
            rise[k] = d > 0.0f ? d : 0.0f;
        }
        double s = 0.0;
        for (std::size_t k = 0; k < bands; ++k) s += rise[k];
        flux[t] = s / static_cast<double>(bands);
    }

    const std::size_t half = std::max<std::size_t>(2, static_cast<std::size_t>(params.median_seconds * rate / H));
    const std::size_t gap = static_cast<std::size_t>(params.min_gap_seconds * rate);
    std::vector<double> scratch;
    for (std::size_t t = 1; t + 1 < frames; ++t) {
        if (flux[t] < flux[t - 1] || flux[t] < flux[t + 1]) continue;
        const std::size_t lo = t > half ? t - half : 0, hi = std::min(frames, t + half + 1);
        scratch.assign(flux.begin() + static_cast<long>(lo), flux.begin() + static_cast<long>(hi));
        std::nth_element(scratch.begin(), scratch.begin() + static_cast<long>(scratch.size() / 2), scratch.end());
        if (flux[t] < scratch[scratch.size() / 2] + params.threshold_db) continue;
        // The new energy entered frame t and was absent from frame t-1: look for the largest
        // rise of a short energy window between the two frames' right halves.
        const std::size_t seg_lo = (t - 1) * H + F / 4, seg_hi = std::min(n, t * H + F);
        const std::size_t w = 32;
        std::size_t best = seg_lo;
        double best_rise = -1.0, before = 0.0, after = 0.0;
        if (seg_lo < w || seg_hi + w > n) {
            best = t * H + F / 2;
        } else {
            for (std::size_t i = 0; i < w; ++i) {
                before += x[seg_lo - w + i] * x[seg_lo - w + i];
                after += x[seg_lo + i] * x[seg_lo + i];
            }
            for (std::size_t i = seg_lo; i < seg_hi; ++i) {
                if (after - before > best_rise) { best_rise = after - before; best = i; }
                before += x[i] * x[i] - x[i - w] * x[i - w];
                after += x[i + w] * x[i + w] - x[i] * x[i];
            }
        }
        if (!onsets.empty() && best < onsets.back() + gap) continue;
        onsets.push_back(std::min(best, n - 1));
    }
    return onsets;
}

}  // namespace warp
