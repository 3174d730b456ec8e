#include "audio/onset.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <kissfft/kiss_fft.h>

#include <kissfft/kissfft.hh>

#include "audio/onset_spectrum_lanes.hpp"
#include "core/fft_lanes.hpp"
#include "warp/avx2_multiversion.hpp"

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

}  // namespace

WARP_AVX2_MULTIVERSION void onset_window_frame(float* frame, const double* window, const double* x,
                                               std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) frame[i] = static_cast<float>(window[i] * x[i]);
}

namespace {

// Bins are summed into bands of kBand before the logarithm: the flux of a broadband onset
// is the same, and 8x fewer logarithms keep the detector cheap.
constexpr std::size_t kBand = 8;

// The STFT's frame and hop and how many frames and bands it has.
struct OnsetFrames {
    std::size_t F, H;  // frame, hop (samples)
    std::size_t frames, bins, bands;
};

// power[t * bands + b]: the power of band b of frame t (Hann-windowed).
std::vector<float> band_powers(const double* x, const OnsetFrames& g) {
    const std::size_t F = g.F, H = g.H, frames = g.frames, bins = g.bins, bands = g.bands;
    std::vector<double> window(F);
    for (std::size_t i = 0; i < F; ++i) window[i] = 0.5 - 0.5 * std::cos(2 * kPi * (i + 0.5) / F);
    std::vector<float> power(frames * bands, 0.0f);
    if (F % 2 == 0) {
        // Eight frames at a time on AVX2 where there is AVX2, else four (the same bits).
        if (!onset_band_powers_avx2(power.data(), x, window.data(), frames, F, H, bands, kBand))
            band_powers_in_lanes<FloatLanes>(power.data(), x, window.data(), frames, F, H, bands, kBand,
                                             kissfft<FloatLanes>(F / 2, false));
        return power;
    }
    // An odd frame: KissFFT's complex transform, frame by frame.
    OddFrameSpectrum fft(F);
    std::vector<float> frame(F);
    for (std::size_t t = 0; t < frames; ++t) {
        onset_window_frame(frame.data(), window.data(), x + t * H, F);
        const kiss_fft_cpx* z = fft.transform(frame.data());
        float* p = power.data() + t * bands;
        for (std::size_t b = 0, k = 0; b < bands; ++b) {
            float sum = 0.0f;
            for (const std::size_t end = std::min(bins, k + kBand); k < end; ++k)
                sum += z[k].r * z[k].r + z[k].i * z[k].i;
            p[b] = sum;
        }
    }
    return power;
}

// The powers in dB, floored floor_db below the loudest frame's mean band; false (power left
// as it was) when the signal is silent.
bool to_floored_db(std::vector<float>& power, const OnsetFrames& g, double floor_db) {
    double loudest = 0.0;
    for (std::size_t t = 0; t < g.frames; ++t) {
        double s = 0.0;
        for (std::size_t k = 0; k < g.bands; ++k) s += power[t * g.bands + k];
        loudest = std::max(loudest, s / static_cast<double>(g.bands));
    }
    if (loudest <= 0.0) return false;
    const float floor = static_cast<float>(loudest * std::pow(10.0, -floor_db / 10.0));
    for (float& p : power) p = 10.0f * std::log10(std::max(p, floor));
    return true;
}

// flux[t]: the mean rise in dB of every band from frame t-1 to frame t (flux[0] = 0).
std::vector<double> spectral_flux(const std::vector<float>& power, const OnsetFrames& g) {
    const std::size_t bands = g.bands;
    std::vector<double> flux(g.frames, 0.0);
    std::vector<float> rise(bands);
    for (std::size_t t = 1; t < g.frames; ++t) {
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
    return flux;
}

// The new energy entered frame t and was absent from frame t-1: the sample of the largest
// rise of a short energy window between the two frames' right halves.
std::size_t sharpest_rise(const double* x, std::size_t n, std::size_t t, const OnsetFrames& g) {
    const std::size_t seg_lo = (t - 1) * g.H + g.F / 4, seg_hi = std::min(n, t * g.H + g.F);
    const std::size_t w = 32;
    if (seg_lo < w || seg_hi + w > n) return t * g.H + g.F / 2;
    std::size_t best = seg_lo;
    double best_rise = -1.0, before = 0.0, after = 0.0;
    for (std::size_t i = 0; i < w; ++i) {
        before += x[seg_lo - w + i] * x[seg_lo - w + i];
        after += x[seg_lo + i] * x[seg_lo + i];
    }
    for (std::size_t i = seg_lo; i < seg_hi; ++i) {
        if (after - before > best_rise) {
            best_rise = after - before;
            best = i;
        }
        before += x[i] * x[i] - x[i - w] * x[i - w];
        after += x[i + w] * x[i + w] - x[i] * x[i];
    }
    return best;
}

}  // namespace

std::vector<std::size_t> detect_onsets(const double* x, std::size_t n, double rate,
                                       const OnsetParams& params) {
    std::vector<std::size_t> onsets;
    const std::size_t F = params.frame, H = params.hop;
    if (n < F + H || F < 8 || H == 0) return onsets;
    const std::size_t frames = 1 + (n - F) / H, bins = F / 2 + 1;
    const OnsetFrames g{F, H, frames, bins, (bins + kBand - 1) / kBand};

    std::vector<float> power = band_powers(x, g);
    if (!to_floored_db(power, g, params.floor_db)) return onsets;
    const std::vector<double> flux = spectral_flux(power, g);

    const std::size_t half =
        std::max<std::size_t>(2, static_cast<std::size_t>(params.median_seconds * rate / H));
    const std::size_t gap = static_cast<std::size_t>(params.min_gap_seconds * rate);
    std::vector<double> scratch;
    for (std::size_t t = 1; t + 1 < frames; ++t) {
        if (flux[t] < flux[t - 1] || flux[t] < flux[t + 1]) continue;
        const std::size_t lo = t > half ? t - half : 0, hi = std::min(frames, t + half + 1);
        scratch.assign(flux.begin() + static_cast<long>(lo), flux.begin() + static_cast<long>(hi));
        std::nth_element(scratch.begin(), scratch.begin() + static_cast<long>(scratch.size() / 2),
                         scratch.end());
        if (flux[t] < scratch[scratch.size() / 2] + params.threshold_db) continue;
        const std::size_t best = sharpest_rise(x, n, t, g);
        if (!onsets.empty() && best < onsets.back() + gap) continue;
        onsets.push_back(std::min(best, n - 1));
    }
    return onsets;
}

}  // namespace warp
