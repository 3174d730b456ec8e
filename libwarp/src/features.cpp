#include "warp/features.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <kissfft.hh>

namespace warp {

namespace {

double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }

struct MelBand {
    std::size_t first_bin = 0;
    std::vector<float> weights;  // triangular weights from first_bin on
};

// Triangular filters equally spaced on the mel scale, in Hz: the same bands at any rate.
std::vector<MelBand> make_mel_bands(std::size_t bands, double lo_hz, double hi_hz,
                                    std::size_t nfft, double rate) {
    std::vector<double> edges(bands + 2);
    const double lo = hz_to_mel(lo_hz), hi = hz_to_mel(hi_hz);
    for (std::size_t b = 0; b < edges.size(); ++b)
        edges[b] = mel_to_hz(lo + (hi - lo) * static_cast<double>(b) / static_cast<double>(bands + 1));
    const double bin_hz = rate / static_cast<double>(nfft);
    std::vector<MelBand> out(bands);
    for (std::size_t b = 0; b < bands; ++b) {
        const double left = edges[b], centre = edges[b + 1], right = edges[b + 2];
        auto first = static_cast<std::size_t>(std::ceil(left / bin_hz));
        auto last = static_cast<std::size_t>(std::floor(right / bin_hz));
        last = std::min(last, nfft / 2);
        out[b].first_bin = first;
        for (std::size_t k = first; k <= last; ++k) {
            const double f = static_cast<double>(k) * bin_hz;
            const double w = f <= centre ? (f - left) / std::max(1e-9, centre - left)
                                         : (right - f) / std::max(1e-9, right - centre);
            out[b].weights.push_back(static_cast<float>(std::max(0.0, w)));
        }
        // A band narrower than one bin at a low rate still needs a weight.
        if (out[b].weights.empty() || *std::max_element(out[b].weights.begin(), out[b].weights.end()) <= 0.0f) {
            out[b].first_bin = std::min(nfft / 2, static_cast<std::size_t>(std::lround(centre / bin_hz)));
            out[b].weights.assign(1, 1.0f);
        }
    }
    return out;
}

}  // namespace

FeatureFrames compute_features(const Track& track, const FeatureParams& params) {
    FeatureFrames out;
    const std::size_t n = track.frames();
    if (n == 0 || !(track.rate > 0) || !(params.hop_seconds > 0)) return out;
    const double rate = track.rate;
    const double seconds = static_cast<double>(n) / rate;

    // Mono with a first-order pre-emphasis, so the formant region counts as much as the
    // low-frequency energy that dominates speech.
    std::vector<float> mono(n, 0.0f);
    const float scale = 1.0f / static_cast<float>(track.channel_count());
    for (const auto& ch : track.channels)
        for (std::size_t i = 0; i < n; ++i) mono[i] += ch[i] * scale;
    for (std::size_t i = n - 1; i > 0; --i) mono[i] -= 0.97f * mono[i - 1];

    const std::size_t count =
        std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(seconds / params.hop_seconds)) + 1);
    out.hop_seconds = seconds / static_cast<double>(count - 1);

    const auto window = std::max<std::size_t>(8, static_cast<std::size_t>(std::lround(params.window_seconds * rate)));
    std::size_t nfft = 16;
    while (nfft < window) nfft *= 2;
    std::vector<float> hann(window);
    for (std::size_t i = 0; i < window; ++i)
        hann[i] = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * M_PI * (static_cast<double>(i) + 0.5) / static_cast<double>(window)));

    const double hi_hz = std::min(params.max_hz, 0.45 * rate);
    const double lo_hz = std::min(params.min_hz, 0.5 * hi_hz);
    const std::size_t bands = std::max<std::size_t>(1, params.mel_bands);
    const std::vector<MelBand> mel = make_mel_bands(bands, lo_hz, hi_hz, nfft, rate);

    const bool mfcc = params.kind == FeatureKind::Mfcc;
    const std::size_t ceps = std::min(bands, std::max<std::size_t>(2, params.mfcc_count));
    out.dims = mfcc ? ceps - 1 : bands;
    out.values.assign(count * out.dims, 0.0f);
    out.energy_db.assign(count, 0.0f);

    // DCT-II basis for the cepstrum (orthonormal up to a constant, which normalising removes).
    std::vector<float> dct;
    if (mfcc) {
        dct.resize((ceps - 1) * bands);
        for (std::size_t c = 1; c < ceps; ++c)
            for (std::size_t b = 0; b < bands; ++b)
                dct[(c - 1) * bands + b] = static_cast<float>(
                    std::cos(M_PI * static_cast<double>(c) * (static_cast<double>(b) + 0.5) / static_cast<double>(bands)));
    }

    // Two real frames per complex FFT (one in the real part, the next in the imaginary part),
    // split by conjugate symmetry: half the transforms.
    kissfft<double> fft(nfft, false);
    std::vector<std::complex<double>> buf(nfft), spec(nfft);
    std::vector<double> power_a(nfft / 2 + 1), power_b(nfft / 2 + 1), band_power(count * bands);
    double loudest = 0.0;
    auto frame_start = [&](std::size_t k) {
        const double centre = static_cast<double>(k) * out.hop_seconds * rate;
        return static_cast<long>(std::lround(centre)) - static_cast<long>(window / 2);
    };
    auto bands_of = [&](std::size_t k, const std::vector<double>& power) {
        for (std::size_t b = 0; b < bands; ++b) {
            double e = 0.0;
            const MelBand& band = mel[b];
            const std::size_t len = std::min(band.weights.size(), nfft / 2 + 1 - std::min(nfft / 2 + 1, band.first_bin));
            const double* pw = power.data() + band.first_bin;
            for (std::size_t w = 0; w < len; ++w) e += band.weights[w] * pw[w];
            band_power[k * bands + b] = e;
            loudest = std::max(loudest, e);
        }
    };
    for (std::size_t k = 0; k < count; k += 2) {
        const bool pair = k + 1 < count;
        const long sa = frame_start(k), sb = pair ? frame_start(k + 1) : 0;
        std::fill(buf.begin(), buf.end(), std::complex<double>(0.0, 0.0));
        for (std::size_t i = 0; i < window; ++i) {
            const long a = sa + static_cast<long>(i), b = sb + static_cast<long>(i);
            const double va = a >= 0 && a < static_cast<long>(n) ? hann[i] * mono[static_cast<std::size_t>(a)] : 0.0;
            const double vb = pair && b >= 0 && b < static_cast<long>(n) ? hann[i] * mono[static_cast<std::size_t>(b)] : 0.0;
            buf[i] = {va, vb};
        }
        fft.transform(buf.data(), spec.data());
        for (std::size_t b = 0; b <= nfft / 2; ++b) {
            const std::complex<double> z = spec[b], w = std::conj(spec[(nfft - b) % nfft]);
            power_a[b] = std::norm(0.5 * (z + w));
            power_b[b] = std::norm(0.5 * (z - w));
        }
        bands_of(k, power_a);
        if (pair) bands_of(k + 1, power_b);
    }

    // Floor 80 dB under the loudest band: silence and faint noise become one flat level
    // instead of amplified noise.
    const double floor = std::max(loudest * 1e-8, 1e-30);
    std::vector<float> logmel(bands);
    for (std::size_t k = 0; k < count; ++k) {
        double mean_power = 0.0;
        for (std::size_t b = 0; b < bands; ++b) {
            const double e = band_power[k * bands + b];
            mean_power += e;
            logmel[b] = static_cast<float>(std::log(e + floor));
        }
        out.energy_db[k] = static_cast<float>(10.0 * std::log10(mean_power / static_cast<double>(bands) + 1e-30));
        float* row = out.values.data() + k * out.dims;
        if (mfcc) {
            for (std::size_t c = 0; c < out.dims; ++c) {
                float acc = 0.0f;
                for (std::size_t b = 0; b < bands; ++b) acc += dct[c * bands + b] * logmel[b];
                row[c] = acc;
            }
        } else {
            std::copy(logmel.begin(), logmel.end(), row);
        }
    }

    if (params.normalise) {
        for (std::size_t d = 0; d < out.dims; ++d) {
            double sum = 0.0, sq = 0.0;
            for (std::size_t k = 0; k < count; ++k) sum += out.values[k * out.dims + d];
            const double mean = sum / static_cast<double>(count);
            for (std::size_t k = 0; k < count; ++k) {
                const double v = out.values[k * out.dims + d] - mean;
                sq += v * v;
            }
            const double dev = std::sqrt(sq / static_cast<double>(count));
            const double inv = dev > 1e-9 ? 1.0 / dev : 0.0;
            for (std::size_t k = 0; k < count; ++k) {
                float& v = out.values[k * out.dims + d];
                v = static_cast<float>((v - mean) * inv);
            }
        }
    }
    return out;
}

}  // namespace warp
