#include "warp/features.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include <kissfft.hh>

#include "warp/error.hpp"

namespace warp {

namespace {

double hz_to_mel(double hz) { return 2595.0 * std::log10(1.0 + hz / 700.0); }
double mel_to_hz(double mel) { return 700.0 * (std::pow(10.0, mel / 2595.0) - 1.0); }

struct MelBand {
    std::size_t first_bin = 0;
    std::vector<float> weights;  // triangular weights from first_bin on
};

// Triangular filters equally spaced on the mel scale, in Hz: the same bands at any rate.
std::vector<MelBand> make_mel_bands(std::size_t bands, double lo_hz, double hi_hz, std::size_t nfft,
                                    double rate) {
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
        if (out[b].weights.empty() ||
            *std::max_element(out[b].weights.begin(), out[b].weights.end()) <= 0.0f) {
            out[b].first_bin = std::min(nfft / 2, static_cast<std::size_t>(std::lround(centre / bin_hz)));
            out[b].weights.assign(1, 1.0f);
        }
    }
    return out;
}

// Every frame's dims values followed by their regression slopes over k-2 .. k+2 (the frames
// repeated at the ends), times weight: frames x (2 dims) values.
std::vector<float> with_slopes(const std::vector<float>& values, std::size_t frames, std::size_t dims,
                               float weight) {
    std::vector<float> out(frames * dims * 2);
    const long last = static_cast<long>(frames) - 1;
    auto row = [&](long k) {
        return values.data() + static_cast<std::size_t>(std::clamp(k, 0L, last)) * dims;
    };
    for (std::size_t k = 0; k < frames; ++k) {
        const long kk = static_cast<long>(k);
        const float *m2 = row(kk - 2), *m1 = row(kk - 1), *p1 = row(kk + 1), *p2 = row(kk + 2);
        float* o = out.data() + k * dims * 2;
        for (std::size_t d = 0; d < dims; ++d) {
            o[d] = values[k * dims + d];
            o[dims + d] = weight * (2.0f * (p2[d] - m2[d]) + (p1[d] - m1[d])) / 10.0f;
        }
    }
    return out;
}

}  // namespace

struct FeatureStream::Impl {
    FeatureParams params;
    std::size_t channels = 0, n = 0;
    double rate = 0.0;
    bool empty = true;  // nothing to compute: finish gives an empty result
    std::size_t count = 0, window = 0, nfft = 16, bands = 0, ceps = 0;
    bool mfcc = false;
    FeatureFrames out;
    std::vector<float> hann;
    std::vector<MelBand> mel;
    std::unique_ptr<kissfft<double>> fft;
    std::vector<std::complex<double>> buf, spec;
    std::vector<double> power_a, power_b, band_power;
    double loudest = 0.0;
    // The mono samples with pre-emphasis from frame held_begin on: what the frames not yet
    // computed still need.
    std::vector<float> held;
    std::size_t held_begin = 0;
    std::size_t pushed = 0;
    float previous = 0.0f;       // the last mono sample before pre-emphasis
    std::size_t next_frame = 0;  // frames are computed in pairs from here

    long frame_start(std::size_t k) const {
        const double centre = static_cast<double>(k) * out.hop_seconds * rate;
        return static_cast<long>(std::lround(centre)) - static_cast<long>(window / 2);
    }
    // The pre-emphasised mono sample at frame a, silence outside what was pushed.
    float sample(long a) const {
        if (a < 0 || a >= static_cast<long>(pushed)) return 0.0f;
        return held[static_cast<std::size_t>(a) - held_begin];
    }
    void bands_of(std::size_t k, const std::vector<double>& power) {
        for (std::size_t b = 0; b < bands; ++b) {
            double e = 0.0;
            const MelBand& band = mel[b];
            const std::size_t len =
                std::min(band.weights.size(), nfft / 2 + 1 - std::min(nfft / 2 + 1, band.first_bin));
            const double* pw = power.data() + band.first_bin;
            for (std::size_t w = 0; w < len; ++w) e += band.weights[w] * pw[w];
            band_power[k * bands + b] = e;
            loudest = std::max(loudest, e);
        }
    }
    // Every pair of frames whose samples are all in (all of them at the end), then the samples
    // no later frame needs dropped.
    void compute_ready(bool at_end) {
        while (next_frame < count) {
            const std::size_t k = next_frame;
            const bool pair = k + 1 < count;
            const long sa = frame_start(k), sb = pair ? frame_start(k + 1) : 0;
            const long need = std::min(static_cast<long>(n), (pair ? sb : sa) + static_cast<long>(window));
            if (!at_end && need > static_cast<long>(pushed)) break;
            // Two real frames per complex FFT (one in the real part, the next in the imaginary
            // part), split by conjugate symmetry: half the transforms.
            for (std::size_t i = 0; i < window; ++i) {
                const long a = sa + static_cast<long>(i), b = sb + static_cast<long>(i);
                const double va = hann[i] * sample(a);
                const double vb = pair ? hann[i] * sample(b) : 0.0;
                buf[i] = {va, vb};
            }
            fft->transform(buf.data(), spec.data());
            for (std::size_t b = 0; b <= nfft / 2; ++b) {
                const std::complex<double> z = spec[b], w = std::conj(spec[(nfft - b) % nfft]);
                power_a[b] = std::norm(0.5 * (z + w));
                power_b[b] = std::norm(0.5 * (z - w));
            }
            bands_of(k, power_a);
            if (pair) bands_of(k + 1, power_b);
            next_frame += 2;
        }
        const long keep_from =
            next_frame < count ? std::max(0L, frame_start(next_frame)) : static_cast<long>(pushed);
        const auto drop = std::min(
            held.size(), static_cast<std::size_t>(std::max(0L, keep_from - static_cast<long>(held_begin))));
        held.erase(held.begin(), held.begin() + static_cast<long>(drop));
        held_begin += drop;
    }
};

FeatureStream::FeatureStream(std::size_t channels, std::size_t frames, double rate,
                             const FeatureParams& params)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.params = params;
    m.channels = channels;
    m.n = frames;
    m.rate = rate;
    m.empty = frames == 0 || channels == 0 || !(rate > 0) || !(params.hop_seconds > 0);
    if (m.empty) return;
    const double seconds = static_cast<double>(frames) / rate;
    m.count =
        std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(seconds / params.hop_seconds)) + 1);
    m.out.hop_seconds = seconds / static_cast<double>(m.count - 1);

    m.window = std::max<std::size_t>(8, static_cast<std::size_t>(std::lround(params.window_seconds * rate)));
    while (m.nfft < m.window) m.nfft *= 2;
    m.hann.resize(m.window);
    for (std::size_t i = 0; i < m.window; ++i)
        m.hann[i] = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * M_PI * (static_cast<double>(i) + 0.5) /
                                                            static_cast<double>(m.window)));

    const double hi_hz = std::min(params.max_hz, 0.45 * rate);
    const double lo_hz = std::min(params.min_hz, 0.5 * hi_hz);
    m.bands = std::max<std::size_t>(1, params.mel_bands);
    m.mel = make_mel_bands(m.bands, lo_hz, hi_hz, m.nfft, rate);
    m.mfcc = params.kind == FeatureKind::Mfcc;
    m.ceps = std::min(m.bands, std::max<std::size_t>(2, params.mfcc_count));
    m.out.dims = m.mfcc ? m.ceps - 1 : m.bands;

    m.fft = std::make_unique<kissfft<double>>(m.nfft, false);
    m.buf.assign(m.nfft, std::complex<double>(0.0, 0.0));
    m.spec.resize(m.nfft);
    m.power_a.resize(m.nfft / 2 + 1);
    m.power_b.resize(m.nfft / 2 + 1);
    m.band_power.resize(m.count * m.bands);
}

FeatureStream::~FeatureStream() = default;

void FeatureStream::push(const float* const* planar, std::size_t frames) {
    Impl& m = *impl_;
    if (m.empty) return;
    frames = std::min(frames, m.n - m.pushed);
    // Mono with a first-order pre-emphasis, so the formant region counts as much as the
    // low-frequency energy that dominates speech.
    const float scale = 1.0f / static_cast<float>(m.channels);
    m.held.reserve(m.held.size() + frames);
    for (std::size_t i = 0; i < frames; ++i) {
        float x = 0.0f;
        for (std::size_t c = 0; c < m.channels; ++c) x += planar[c][i] * scale;
        m.held.push_back(m.pushed + i == 0 ? x : x - 0.97f * m.previous);
        m.previous = x;
    }
    m.pushed += frames;
    m.compute_ready(false);
}

double FeatureStream::quiet_depth_db() {
    Impl& m = *impl_;
    if (m.empty) return kFeatureFloorDb;
    m.compute_ready(true);
    std::vector<double> mean(m.count, 0.0);
    for (std::size_t k = 0; k < m.count; ++k) {
        for (std::size_t b = 0; b < m.bands; ++b) mean[k] += m.band_power[k * m.bands + b];
        mean[k] /= static_cast<double>(m.bands);
    }
    auto at = mean.begin() + static_cast<long>(mean.size() / 10);
    std::nth_element(mean.begin(), at, mean.end());
    if (!(*at > 0.0) || !(m.loudest > 0.0)) return kFeatureFloorDb;
    return std::min(kFeatureFloorDb, 10.0 * std::log10(m.loudest / *at));
}

FeatureFrames FeatureStream::finish() { return finish(impl_->params.floor_db); }

FeatureFrames FeatureStream::finish(double floor_db) {
    Impl& m = *impl_;
    if (m.empty) return {};
    m.compute_ready(true);
    FeatureFrames out = std::move(m.out);
    const std::size_t count = m.count, bands = m.bands;
    out.values.assign(count * out.dims, 0.0f);
    out.energy_db.assign(count, 0.0f);

    // DCT-II basis for the cepstrum (orthonormal up to a constant, which normalising removes).
    std::vector<float> dct;
    if (m.mfcc) {
        dct.resize((m.ceps - 1) * bands);
        for (std::size_t c = 1; c < m.ceps; ++c)
            for (std::size_t b = 0; b < bands; ++b)
                dct[(c - 1) * bands + b] =
                    static_cast<float>(std::cos(M_PI * static_cast<double>(c) *
                                                (static_cast<double>(b) + 0.5) / static_cast<double>(bands)));
    }

    // Under the floor, silence and faint noise become one flat level instead of amplified noise.
    const double floor = std::max(m.loudest * std::pow(10.0, -floor_db / 10.0), 1e-30);
    std::vector<float> logmel(bands);
    for (std::size_t k = 0; k < count; ++k) {
        double mean_power = 0.0;
        for (std::size_t b = 0; b < bands; ++b) {
            const double e = m.band_power[k * bands + b];
            mean_power += e;
            logmel[b] = static_cast<float>(std::log(e + floor));
        }
        out.energy_db[k] =
            static_cast<float>(10.0 * std::log10(mean_power / static_cast<double>(bands) + 1e-30));
        float* row = out.values.data() + k * out.dims;
        if (m.mfcc) {
            for (std::size_t c = 0; c < out.dims; ++c) {
                float acc = 0.0f;
                for (std::size_t b = 0; b < bands; ++b) acc += dct[c * bands + b] * logmel[b];
                row[c] = acc;
            }
        } else {
            std::copy(logmel.begin(), logmel.end(), row);
        }
    }
    std::vector<double>().swap(m.band_power);  // freed: assigning {} would keep the capacity

    if (m.params.normalise) {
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
    if (m.params.delta_weight > 0) {
        out.values = with_slopes(out.values, count, out.dims, static_cast<float>(m.params.delta_weight));
        out.dims *= 2;
    }
    m.empty = true;  // finished: a second finish gives an empty result
    return out;
}

FeatureFrames compute_features(const Track& track, const FeatureParams& params) {
    FeatureStream stream(track.channel_count(), track.frames(), track.rate, params);
    std::vector<const float*> planar;
    for (const auto& ch : track.channels) planar.push_back(ch.data());
    stream.push(planar.data(), track.frames());
    return stream.finish();
}

double shared_floor_db(double guide_depth_db, double dub_depth_db) {
    return std::clamp(std::min(guide_depth_db, dub_depth_db), kMinSharedFloorDb, kFeatureFloorDb);
}

TakeFeatures finish_at_shared_floor(FeatureStream& guide, FeatureStream& dub) {
    const double floor_db = shared_floor_db(guide.quiet_depth_db(), dub.quiet_depth_db());
    TakeFeatures out;
    out.dub = dub.finish(floor_db);
    out.guide = guide.finish(floor_db);
    return out;
}

void refuse_silence(float peak, const std::string& role) {
    if (peak < kSilentPeak) throw Error("the " + role + " is silent (peak below -80 dBFS)");
}

}  // namespace warp
