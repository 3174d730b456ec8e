#include "warp/onset.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <vector>

#include "warp/dct4.hpp"

namespace warp {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Complex FFTs of a power-of-two size N, four at once: sample i of the four transforms is one
// vector of four doubles (GCC/Clang vector extension; two SSE2 registers on plain x86-64), real
// and imaginary parts in separate arrays. KissFFT does one transform at a time, scalar; every
// step here is the same for the four, so each is one vector operation. Radix-2 decimation in
// time, input in bit-reversed order; twiddles e^{-2 pi i k / N} in double, so the spectrum
// agrees with KissFFT's to rounding. Elementwise IEEE operations only: the result does not
// depend on how the compiler maps the vectors to registers.
typedef double Lanes __attribute__((vector_size(4 * sizeof(double))));
constexpr std::size_t kLanes = 4;

class LaneFft {
public:
    explicit LaneFft(std::size_t n) : n_(n), wr_(new Lanes[n / 2]), wi_(new Lanes[n / 2]), rev_(n) {
        // Each twiddle already in every lane: a broadcast in the loop goes through memory.
        for (std::size_t k = 0; k < n / 2; ++k) {
            const double phase = -2 * kPi * static_cast<double>(k) / static_cast<double>(n);
            const double c = std::cos(phase), s = std::sin(phase);
            wr_[k] = Lanes{c, c, c, c};
            wi_[k] = Lanes{s, s, s, s};
        }
        std::size_t bits = 0;
        while ((std::size_t{1} << bits) < n) ++bits;
        for (std::size_t i = 0; i < n; ++i) {
            std::size_t r = 0;
            for (std::size_t b = 0; b < bits; ++b) r |= ((i >> b) & 1) << (bits - 1 - b);
            rev_[i] = r;
        }
    }
    static bool fits(std::size_t n) { return n >= 4 && (n & (n - 1)) == 0; }
    // Where input sample i goes (the transform takes its input in bit-reversed order).
    std::size_t slot(std::size_t i) const { return rev_[i]; }

    void transform(Lanes* __restrict re, Lanes* __restrict im) const {
        // Length-2 butterflies: the twiddle is 1.
        for (std::size_t s = 0; s < n_; s += 2) {
            const Lanes ur = re[s], ui = im[s], vr = re[s + 1], vi = im[s + 1];
            re[s] = ur + vr; im[s] = ui + vi;
            re[s + 1] = ur - vr; im[s + 1] = ui - vi;
        }
        for (std::size_t half = 2; half < n_; half *= 2) {
            const std::size_t step = n_ / (2 * half);
            for (std::size_t s = 0; s < n_; s += 2 * half) {
                for (std::size_t j = 0; j < half; ++j) {
                    const Lanes w_r = wr_[j * step], w_i = wi_[j * step];
                    const std::size_t a = s + j, b = a + half;
                    const Lanes br = re[b], bi = im[b];
                    const Lanes vr = br * w_r - bi * w_i, vi = br * w_i + bi * w_r;
                    const Lanes ur = re[a], ui = im[a];
                    re[a] = ur + vr; im[a] = ui + vi;
                    re[b] = ur - vr; im[b] = ui - vi;
                }
            }
        }
    }

private:
    std::size_t n_;
    std::unique_ptr<Lanes[]> wr_, wi_;
    std::vector<std::size_t> rev_;
};

}  // namespace

std::vector<std::size_t> detect_onsets(const double* x, std::size_t n, double rate,
                                       const OnsetParams& params) {
    std::vector<std::size_t> onsets;
    const std::size_t F = params.frame, H = params.hop;
    if (n < F + H || F < 8 || H == 0) return onsets;
    const std::size_t frames = 1 + (n - F) / H, bins = F / 2 + 1;

    // Two real frames per complex FFT (one in the real part, the next in the imaginary part).
    std::vector<double> window(F);
    for (std::size_t i = 0; i < F; ++i) window[i] = 0.5 - 0.5 * std::cos(2 * kPi * (i + 0.5) / F);
    // Bins are summed into bands of kBand before the logarithm: the flux of a broadband onset
    // is the same, and 8x fewer logarithms keep the detector cheap.
    constexpr std::size_t kBand = 8;
    const std::size_t bands = (bins + kBand - 1) / kBand;
    std::vector<float> power(frames * bands, 0.0f);
    // Frame a's spectrum is the conjugate-even part of Z, frame b's the conjugate-odd part:
    // A[k] = (Z[k] + conj Z[F-k]) / 2, B[k] = (Z[k] - conj Z[F-k]) / 2i.
    const auto add_power = [&](float* pa, float* pb, const double* zr, const double* zi, std::size_t stride) {
        for (std::size_t k = 0; k < bins; ++k) {
            const std::size_t m = (k == 0 ? 0 : F - k) * stride;
            const double r = zr[k * stride], i = zi[k * stride], wr = zr[m], wi = -zi[m];
            const double ar = 0.5 * (r + wr), ai = 0.5 * (i + wi);
            pa[k / kBand] += static_cast<float>(ar * ar + ai * ai);
            if (pb) {
                const double br = 0.5 * (r - wr), bi = 0.5 * (i - wi);
                pb[k / kBand] += static_cast<float>(br * br + bi * bi);
            }
        }
    };
    if (LaneFft::fits(F)) {
        // kLanes transforms (2 kLanes frames) at a time.
        const LaneFft fft(F);
        std::unique_ptr<Lanes[]> re(new Lanes[F]), im(new Lanes[F]);
        typedef float LaneFloats __attribute__((vector_size(kLanes * sizeof(float))));
        for (std::size_t t0 = 0; t0 < frames; t0 += 2 * kLanes) {
            if (t0 + 2 * kLanes <= frames) {
                // Every lane has both its frames: sample i of the eight frames as two vectors.
                const double* f = x + t0 * H;
                for (std::size_t i = 0; i < F; ++i) {
                    const double w = window[i];
                    const std::size_t at = fft.slot(i);
                    re[at] = Lanes{w * f[i], w * f[2 * H + i], w * f[4 * H + i], w * f[6 * H + i]};
                    im[at] = Lanes{w * f[H + i], w * f[3 * H + i], w * f[5 * H + i], w * f[7 * H + i]};
                }
            } else {
                for (std::size_t l = 0; l < kLanes; ++l) {
                    const std::size_t t = t0 + 2 * l;
                    const double* a = t < frames ? x + t * H : nullptr;
                    const double* b = t + 1 < frames ? x + (t + 1) * H : nullptr;
                    for (std::size_t i = 0; i < F; ++i) {
                        const std::size_t at = fft.slot(i);
                        re[at][l] = a ? window[i] * a[i] : 0.0;
                        im[at][l] = b ? window[i] * b[i] : 0.0;
                    }
                }
            }
            fft.transform(re.get(), im.get());
            // The same arithmetic as add_power, for the four transforms at once; each frame's
            // bands are still summed bin after bin in float.
            float* pa[kLanes];
            float* pb[kLanes];
            for (std::size_t l = 0; l < kLanes; ++l) {
                const std::size_t t = t0 + 2 * l;
                pa[l] = t < frames ? power.data() + t * bands : nullptr;
                pb[l] = t + 1 < frames ? power.data() + (t + 1) * bands : nullptr;
            }
            for (std::size_t k = 0; k < bins; ++k) {
                const std::size_t m = k == 0 ? 0 : F - k;
                const Lanes r = re[k], i = im[k], wr = re[m], wi = -im[m];
                const Lanes ar = 0.5 * (r + wr), ai = 0.5 * (i + wi);
                const Lanes br = 0.5 * (r - wr), bi = 0.5 * (i - wi);
                const LaneFloats fa = __builtin_convertvector(ar * ar + ai * ai, LaneFloats);
                const LaneFloats fb = __builtin_convertvector(br * br + bi * bi, LaneFloats);
                for (std::size_t l = 0; l < kLanes; ++l) {
                    if (pa[l]) pa[l][k / kBand] += fa[l];
                    if (pb[l]) pb[l][k / kBand] += fb[l];
                }
            }
        }
    } else {
        Fft fft(F);
        std::vector<std::complex<double>> in(F), out(F);
        std::vector<double> zr(F), zi(F);
        for (std::size_t t = 0; t < frames; t += 2) {
            const double* a = x + t * H;
            const double* b = t + 1 < frames ? x + (t + 1) * H : nullptr;
            for (std::size_t i = 0; i < F; ++i) in[i] = {window[i] * a[i], b ? window[i] * b[i] : 0.0};
            fft.forward(out.data(), in.data());
            for (std::size_t k = 0; k < F; ++k) { zr[k] = out[k].real(); zi[k] = out[k].imag(); }
            float* pa = power.data() + t * bands;
            add_power(pa, b ? pa + bands : nullptr, zr.data(), zi.data(), 1);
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
