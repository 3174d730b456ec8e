#include "warp/beats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parabola.hpp"
#include "warp/features.hpp"

namespace warp {

FeatureParams onset_feature_params(double hop_seconds) {
    FeatureParams fp;
    fp.hop_seconds = hop_seconds;
    fp.window_seconds = 0.032;
    fp.normalise = false;
    fp.delta_weight = 0.0;
    return fp;
}

std::vector<double> onset_strength(const Track& audio, double hop_seconds) {
    return onset_strength(compute_features(audio, onset_feature_params(hop_seconds)));
}

std::vector<double> onset_strength(const FeatureFrames& f) {
    const std::size_t n = f.frames();
    std::vector<double> o(n, 0.0);
    if (n < 3) return {};
    for (std::size_t k = 1; k < n; ++k) {
        double s = 0.0;
        for (std::size_t d = 0; d < f.dims; ++d) s += std::max(0.0f, f.frame(k)[d] - f.frame(k - 1)[d]);
        o[k] = s / static_cast<double>(f.dims);
    }
    // A local mean removed so that a loud passage does not count as one long onset.
    const auto half = static_cast<std::size_t>(std::lround(0.5 / f.hop_seconds));
    std::vector<double> prefix(n + 1, 0.0);
    for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + o[k];
    std::vector<double> out(n);
    double sq = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t a = k > half ? k - half : 0, b = std::min(n, k + half + 1);
        out[k] = std::max(0.0, o[k] - (prefix[b] - prefix[a]) / static_cast<double>(b - a));
        sq += out[k] * out[k];
    }
    const double dev = std::sqrt(sq / static_cast<double>(n));
    if (dev > 0)
        for (double& v : out) v /= dev;
    return out;
}

Beats track_beats(const Track& audio, const BeatParams& params) {
    return track_beats(compute_features(audio, onset_feature_params(params.hop_seconds)), params);
}

namespace {

// Unbiased autocorrelation of o over [lo - 1, top], normalised by the lag-0 value r0.
std::vector<double> autocorrelation(const std::vector<double>& o, std::size_t lo, std::size_t hi,
                                    std::size_t top, double r0) {
    const std::size_t n = o.size();
    std::vector<double> r(std::max(hi + 2, top + 1), 0.0);
    for (std::size_t lag = lo - 1; lag <= top; ++lag) {
        double s = 0.0;
        for (std::size_t k = 0; k + lag < n; ++k) s += o[k] * o[k + lag];
        r[lag] = s / static_cast<double>(n - lag) / r0;
    }
    return r;
}

// Tempo: autocorrelation (unbiased) under the log-Gaussian prior, each lag scored by the mean
// of its first four multiples (a comb, after Ellis's TPS2, 2007 §3.2, which adds only the
// double). The unbiased autocorrelation of a steady band barely decays, so every metrical level
// peaks almost as high: one and a half beats (kick and off-beat hi-hat) or two beats (snare on 2
// and 4) can outscore the beat by a hair. The beat's multiples are all bars and beats; a level
// of one and a half beats has every other multiple off the beat, and two beats' comb is no
// higher than the beat's, so the prior's lean to 120 BPM decides. Sets beats' tempo fields and
// returns the period in frames, or 0 where no tempo stands out.
double estimate_period(Beats& beats, const std::vector<double>& o, double hop, const BeatParams& params) {
    const std::size_t n = o.size();
    const auto lo =
        std::max<std::size_t>(2, static_cast<std::size_t>(std::floor(60.0 / params.max_bpm / hop)));
    const auto hi = std::min(n / 2, static_cast<std::size_t>(std::ceil(60.0 / params.min_bpm / hop)));
    if (hi <= lo + 1) return 0.0;
    double r0 = 0.0;
    for (double v : o) r0 += v * v;
    r0 /= static_cast<double>(n);
    if (!(r0 > 0)) return 0.0;
    const std::size_t top = std::min(n - 1, 2 * hi + 2);
    const std::vector<double> r = autocorrelation(o, lo, hi, top, r0);
    const double prior_lag = 60.0 / params.prior_bpm / hop;
    std::size_t best = 0;
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t lag = lo; lag <= hi; ++lag) {
        if (!(r[lag] >= r[lag - 1] && r[lag] >= r[lag + 1])) continue;
        const double oct = std::log2(static_cast<double>(lag) / prior_lag) / params.prior_octaves;
        double comb = 0.0;
        std::size_t multiples = 0;
        for (std::size_t k = 1; k <= 4 && k * lag + 1 <= top; ++k, ++multiples) {
            double m = 0.0;
            for (std::size_t d = k * lag - 1; d <= k * lag + 1; ++d) m = std::max(m, r[d]);
            comb += m;
        }
        const double score = comb / static_cast<double>(multiples) * std::exp(-0.5 * oct * oct);
        if (score > best_score) {
            best_score = score;
            best = lag;
        }
    }
    if (best == 0 || !(r[best] > 0.1)) return 0.0;
    double period = static_cast<double>(best);
    const double den = r[best - 1] - 2 * r[best] + r[best + 1];
    if (den < 0) period += std::clamp(0.5 * (r[best - 1] - r[best + 1]) / den, -0.5, 0.5);
    beats.tempo_strength = std::clamp(r[best], 0.0, 1.0);
    beats.period_seconds = period * hop;
    beats.bpm = 60.0 / beats.period_seconds;
    return period;
}

// Dynamic programming: score(t) = o(t) + max over p in [t - 2P, t - P/2] of
// score(p) - alpha log^2((t - p) / P); from[t] is the p chosen (-1: none).
struct BeatPath {
    std::vector<double> score;
    std::vector<long> from;
};

BeatPath beat_path(const std::vector<double>& o, double period, double tightness) {
    const std::size_t n = o.size();
    BeatPath path{std::vector<double>(n), std::vector<long>(n, -1)};
    const auto pmin = static_cast<long>(std::floor(period / 2)),
               pmax = static_cast<long>(std::ceil(2 * period));
    std::vector<double> penalty(static_cast<std::size_t>(pmax + 1), 0.0);
    for (long d = std::max(1L, pmin); d <= pmax; ++d) {
        const double l = std::log(static_cast<double>(d) / period);
        penalty[static_cast<std::size_t>(d)] = tightness * l * l;
    }
    for (std::size_t t = 0; t < n; ++t) {
        double bestp = -std::numeric_limits<double>::infinity();
        long arg = -1;
        for (long d = std::max(1L, pmin); d <= pmax && d <= static_cast<long>(t); ++d) {
            const double v =
                path.score[t - static_cast<std::size_t>(d)] - penalty[static_cast<std::size_t>(d)];
            if (v > bestp) {
                bestp = v;
                arg = static_cast<long>(t) - d;
            }
        }
        path.score[t] = o[t] + (arg >= 0 ? std::max(0.0, bestp) : 0.0);
        path.from[t] = arg >= 0 && bestp > 0 ? arg : -1;
    }
    return path;
}

// The beat times in seconds: the path back from the best score within the last period, each
// beat at the envelope's parabolic peak.
std::vector<double> beat_times(const std::vector<double>& o, const BeatPath& path, double period,
                               double hop) {
    const std::size_t n = o.size();
    const std::size_t tail =
        n > static_cast<std::size_t>(period) + 1 ? n - static_cast<std::size_t>(period) - 1 : 0;
    long t =
        static_cast<long>(std::max_element(path.score.begin() + static_cast<long>(tail), path.score.end()) -
                          path.score.begin());
    std::vector<double> times;
    while (t >= 0) {
        double x = static_cast<double>(t);
        const auto u = static_cast<std::size_t>(t);
        if (u > 0 && u + 1 < n) {
            const double a = o[u - 1], b = o[u], c = o[u + 1];
            if (b >= a && b >= c && a - 2 * b + c < 0) x += parabola_vertex_offset(a, b, c);
        }
        times.push_back(x * hop);
        t = path.from[static_cast<std::size_t>(t)];
    }
    std::reverse(times.begin(), times.end());
    return times;
}

}  // namespace

Beats track_beats(const FeatureFrames& frames, const BeatParams& params) {
    Beats beats;
    const std::vector<double> o = onset_strength(frames);
    if (o.size() < 4) return beats;
    const double hop = frames.hop_seconds;  // the soundtrack's duration / (n - 1)
    const double period = estimate_period(beats, o, hop, params);
    if (period == 0.0) return beats;
    beats.times = beat_times(o, beat_path(o, period, params.tightness), period, hop);
    return beats;
}

}  // namespace warp
