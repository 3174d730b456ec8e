#include "warp/onset.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <memory>
#include <vector>

#include <kissfft/kiss_fft.h>

#include <kissfft/kissfft.hh>

#include "fft_lanes.hpp"
#include "vector_clones.hpp"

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
        for (std::size_t t0 = 0; t0 < frames; t0 += L) {
            const std::size_t count = std::min(L, frames - t0);
            const double* src = x + t0 * H;
            if (count == L) {
                for (std::size_t i = 0; i < F; ++i) {
                    FloatLanes::Vector v;
                    for (std::size_t f = 0; f < L; ++f) v[f] = static_cast<float>(window[i] * src[f * H + i]);
                    batch[i].v = v;
                }
            } else {
                for (std::size_t i = 0; i < F; ++i) {
                    FloatLanes::Vector v{};
                    for (std::size_t f = 0; f < count; ++f) v[f] = static_cast<float>(window[i] * src[f * H + i]);
                    batch[i].v = v;
                }
            }
            fft.transform_real(batch.data(), z.data());
            // Bin k's power for k < bins: transform_real keeps bin F/2 (real) in bin 0's imaginary part.
            const auto bin_power = [&](std::size_t k) -> FloatLanes::Vector {
                if (k == 0) return z[0].real().v * z[0].real().v;
                if (k == half) return z[0].imag().v * z[0].imag().v;
                return z[k].real().v * z[k].real().v + z[k].imag().v * z[k].imag().v;
            };
            for (std::size_t b = 0, k = 0; b < bands; ++b) {
                FloatLanes::Vector sum{};
                for (const std::size_t end = std::min(bins, k + kBand); k < end; ++k) sum += bin_power(k);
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
    for (std::size_t t = 1; t < frames; ++t) {
        double s = 0.0;
        for (std::size_t k = 0; k < bands; ++k)
            s += std::max(0.0f, power[t * bands + k] - power[(t - 1) * bands + k]);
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
