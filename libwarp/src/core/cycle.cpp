#include "warp/cycle.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "core/dct4.hpp"
#include "core/parabola.hpp"

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::size_t next_power_of_two(std::size_t n) {
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
}

// Linear autocorrelation of y (zero-padded to at least 2n, so lags do not wrap), lags 0..n-1.
std::vector<double> raw_autocorrelation(const std::vector<double>& y) {
    const std::size_t n = y.size();
    const std::size_t m = next_power_of_two(2 * n);
    Fft fft(m);
    std::vector<std::complex<double>> a(m), b(m);
    for (std::size_t i = 0; i < n; ++i) a[i] = y[i];
    fft.forward(b.data(), a.data());
    // |Y|^2 is real and even, so its forward transform equals its inverse transform times m.
    for (std::size_t i = 0; i < m; ++i) a[i] = std::norm(b[i]);
    fft.forward(b.data(), a.data());
    std::vector<double> rho(n);
    for (std::size_t i = 0; i < n; ++i) rho[i] = b[i].real() / static_cast<double>(m);
    return rho;
}

std::vector<double> hann(std::size_t n) {
    std::vector<double> w(n, 1.0);
    if (n < 2) return w;
    for (std::size_t i = 0; i < n; ++i) w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * (i + 0.5) / n);
    return w;
}

// Long clips: the search needs only the lags up to max_seconds, but a whole-clip transform of a
// 100,000-frame curve costs two 262,144-point FFTs per curve, a third of a long stretch. Instead
// the autocorrelation is estimated from kExcerpts excerpts spread evenly over the clip (centred
// at 1/8, 3/8, 5/8, 7/8 of it), each mean-removed and Hann-windowed on its own, their raw
// autocorrelations summed: the same estimator as on the whole clip, over a sample of it. Each
// excerpt holds at least 16 of the longest cycles searched, so its autocorrelation at every
// searched lag is well measured, and excerpts from all four quarters keep the estimate
// representative of a clip whose cadence changes along it (a per-excerpt mean also follows a
// slow drift better than one mean for the whole clip). Clips up to kExcerpts excerpts long (every
// real file we have) are analysed whole, exactly as before.
constexpr std::size_t kExcerpts = 4;  // even: the excerpts are transformed two per complex FFT

struct LagEstimate {
    std::vector<double> rho;    // raw autocorrelation (summed over excerpts), lags 0 .. lags-1
    std::vector<double> taper;  // the same for the window alone
};

// The excerpt length for `lags` lags: the FFT size is a power of two at least 17 x lags (and at
// least 2048), and the excerpt fills it but for the lags that keep the correlation linear.
std::size_t excerpt_length(std::size_t lags) {
    return std::max<std::size_t>(2048, next_power_of_two(17 * lags)) - lags;
}

LagEstimate excerpt_estimate(const float* x, std::size_t n, std::size_t lags) {
    const std::size_t length = excerpt_length(lags);
    const std::size_t m = length + lags;
    const Fft fft(m);
    const std::vector<double> w = hann(length);
    std::vector<std::complex<double>> a(m), b(m);
    std::vector<double> power(m, 0.0);
    for (std::size_t k = 0; k < kExcerpts; k += 2) {
        // Two real excerpts in one complex transform: a = x_k + i x_{k+1}; then
        // |X_k(f)|^2 + |X_{k+1}(f)|^2 = (|A(f)|^2 + |A(-f)|^2) / 2.
        std::fill(a.begin(), a.end(), std::complex<double>(0.0, 0.0));
        for (std::size_t part = 0; part < 2; ++part) {
            const double centre =
                (2.0 * static_cast<double>(k + part) + 1.0) / (2.0 * kExcerpts) * static_cast<double>(n);
            const std::size_t start =
                std::min(n - length,
                         static_cast<std::size_t>(std::max(0.0, centre - 0.5 * static_cast<double>(length))));
            double mean = 0.0;
            for (std::size_t i = 0; i < length; ++i) mean += x[start + i];
            mean /= static_cast<double>(length);
            for (std::size_t i = 0; i < length; ++i) {
                const double v = w[i] * (x[start + i] - mean);
                if (part == 0)
                    a[i].real(v);
                else
                    a[i].imag(v);
            }
        }
        fft.forward(b.data(), a.data());
        for (std::size_t f = 0; f < m; ++f) power[f] += 0.5 * (std::norm(b[f]) + std::norm(b[(m - f) % m]));
    }
    // The summed power spectrum is real and even: its forward transform is m times its inverse.
    for (std::size_t f = 0; f < m; ++f) a[f] = power[f];
    fft.forward(b.data(), a.data());
    LagEstimate e;
    e.rho.resize(lags);
    for (std::size_t i = 0; i < lags; ++i) e.rho[i] = b[i].real() / static_cast<double>(m);
    // Every excerpt has the same window: kExcerpts times its autocorrelation, and the factor
    // cancels in the confidence, so one is enough.
    std::fill(a.begin(), a.end(), std::complex<double>(0.0, 0.0));
    for (std::size_t i = 0; i < length; ++i) a[i] = w[i];
    fft.forward(b.data(), a.data());
    for (std::size_t f = 0; f < m; ++f) a[f] = std::norm(b[f]);
    fft.forward(b.data(), a.data());
    e.taper.resize(lags);
    for (std::size_t i = 0; i < lags; ++i) e.taper[i] = b[i].real() / static_cast<double>(m);
    return e;
}

}  // namespace

std::vector<double> autocorrelation(const float* x, std::size_t n) {
    std::vector<double> y(n);
    double mean = 0.0;
    for (std::size_t i = 0; i < n; ++i) mean += x[i];
    mean = n ? mean / n : 0.0;
    const std::vector<double> w = hann(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = w[i] * (x[i] - mean);
    std::vector<double> rho = raw_autocorrelation(y);
    const double zero = n ? rho[0] : 0.0;
    for (double& r : rho) r = zero > 1e-300 ? r / zero : 0.0;
    return rho;
}

namespace {

// The normalised autocorrelation and the window's own, lags 0 .. lags - 1 at least (the whole
// clip, or its excerpts when it is long); false for a constant curve.
bool lag_estimate(const float* x, std::size_t n, std::size_t lags, std::vector<double>& rho,
                  std::vector<double>& taper) {
    if (n <= kExcerpts * excerpt_length(lags)) {
        rho = autocorrelation(x, n);
        if (rho[0] == 0.0) return false;  // constant curve
        // The window's own autocorrelation: dividing by it undoes the Hann taper's decay, so the
        // confidence of a perfectly periodic curve is 1 at every multiple of its period.
        taper = raw_autocorrelation(hann(n));
        return true;
    }
    LagEstimate e = excerpt_estimate(x, n, lags);
    if (!(e.rho[0] > 1e-300)) return false;  // constant curve
    for (double& r : e.rho) r /= e.rho[0];
    e.rho[0] = 1.0;
    rho = std::move(e.rho);
    taper = std::move(e.taper);
    return true;
}

}  // namespace

double confidence_at_lag(const float* x, std::size_t n, double lag) {
    if (n < 4 || !(lag >= 1.0) || !(lag + 1.0 < static_cast<double>(n))) return 0.0;
    const auto i = static_cast<std::size_t>(std::floor(lag));
    std::vector<double> rho, taper;
    if (!lag_estimate(x, n, std::min(n, i + 2), rho, taper)) return 0.0;
    const double f = lag - static_cast<double>(i);
    const auto at = [&](std::size_t k) { return taper[k] > 1e-300 ? rho[k] / taper[k] * taper[0] : 0.0; };
    return std::clamp((1.0 - f) * at(i) + f * at(i + 1), -1.0, 1.0);
}

Cycle detect_cycle(const float* x, std::size_t n, double rate, const CycleParams& params) {
    Cycle result;
    if (n < 4 || !(rate > 0)) return result;
    const std::size_t lo =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(params.min_seconds * rate)));
    // At least two cycles must fit for a lag to be measured.
    const std::size_t hi =
        std::min<std::size_t>(n / 2, static_cast<std::size_t>(std::ceil(params.max_seconds * rate)));
    const std::size_t lags = hi + 2;  // the search reads rho up to hi + 1
    std::vector<double> rho, taper;
    if (!lag_estimate(x, n, lags, rho, taper)) return result;

    std::size_t best = 0;
    for (std::size_t i = std::max<std::size_t>(lo, 1); i + 1 < n && i <= hi; ++i) {
        if (rho[i] > rho[i - 1] && rho[i] >= rho[i + 1] && (best == 0 || rho[i] > rho[best])) best = i;
    }
    if (best == 0) return result;
    double lag = static_cast<double>(best);
    lag += parabola_vertex_offset(rho[best - 1], rho[best], rho[best + 1]);
    const double normalised = (rho[best] / taper[best]) * (taper[0] / 1.0);
    result.frames = lag;
    result.seconds = lag / rate;
    result.confidence = std::clamp(normalised, -1.0, 1.0);
    result.found = result.confidence >= params.min_confidence;
    return result;
}

Cycle detect_group_cycle(const Track& track, const std::vector<std::size_t>& channels,
                         const CycleParams& params) {
    Cycle best;
    for (std::size_t c : channels) {
        if (c >= track.channel_count()) continue;
        const Cycle cycle = detect_cycle(track.channels[c].data(), track.frames(), track.rate, params);
        if (cycle.found && (!best.found || cycle.frames > best.frames)) best = cycle;
        if (!best.found && cycle.confidence > best.confidence) best = cycle;
    }
    return best;
}

Cycle detect_closing_cycle(const Track& track, const std::vector<std::size_t>& channels,
                           const std::vector<double>& scale, const CycleParams& params) {
    Cycle result;
    const std::size_t n = track.frames();
    const double rate = track.rate;
    if (n < 8 || !(rate > 0) || channels.empty()) return result;
    const std::size_t lo =
        std::max<std::size_t>(n / 2 + 1, static_cast<std::size_t>(std::ceil(params.min_seconds * rate)));
    // Three frames of overlap at least: two velocities to compare, and a neighbour on each side.
    const std::size_t hi =
        std::min<std::size_t>(n - 3, static_cast<std::size_t>(std::floor(params.max_seconds * rate)));
    if (lo + 1 > hi) return result;
    std::vector<std::vector<double>> x;
    double var_x = 0.0, var_v = 0.0;
    for (std::size_t c : channels) {
        if (c >= track.channel_count() || c >= scale.size() || !(scale[c] > 0)) continue;
        std::vector<double> v(n);
        for (std::size_t t = 0; t < n; ++t) v[t] = track.channels[c][t] / scale[c];
        double mean = 0.0, mean_d = 0.0;
        for (std::size_t t = 0; t < n; ++t) mean += v[t];
        mean /= static_cast<double>(n);
        for (std::size_t t = 1; t < n; ++t) mean_d += v[t] - v[t - 1];
        mean_d /= static_cast<double>(n - 1);
        for (std::size_t t = 0; t < n; ++t) var_x += (v[t] - mean) * (v[t] - mean) / static_cast<double>(n);
        for (std::size_t t = 1; t < n; ++t) {
            const double d = v[t] - v[t - 1] - mean_d;
            var_v += d * d / static_cast<double>(n - 1);
        }
        x.push_back(std::move(v));
    }
    if (x.empty() || !(var_x > 1e-18) || !(var_v > 1e-18)) return result;
    var_x /= static_cast<double>(x.size());
    var_v /= static_cast<double>(x.size());
    // confidence at lag P, for P in [lo - 1, hi + 1] (the neighbours of the searched range).
    auto confidence = [&](std::size_t P) {
        double dx = 0.0, dv = 0.0;
        for (const std::vector<double>& v : x) {
            for (std::size_t t = 0; t + P < n; ++t) dx += (v[t + P] - v[t]) * (v[t + P] - v[t]);
            for (std::size_t t = 0; t + P + 1 < n; ++t) {
                const double d = (v[t + P + 1] - v[t + P]) - (v[t + 1] - v[t]);
                dv += d * d;
            }
        }
        dx /= static_cast<double>((n - P) * x.size());
        dv /= static_cast<double>((n - P - 1) * x.size());
        return 1.0 - 0.5 * (dx / (2.0 * var_x) + dv / (2.0 * var_v));
    };
    // Still frames match any other still frames, pose and (zero) velocity: a clip that starts
    // and ends at rest is not a cycle. A lag counts only where the frames it compares move at
    // least a quarter as much as the clip does on average.
    std::vector<double> speed(n, 0.0);
    double mean_speed = 0.0;
    for (std::size_t t = 0; t + 1 < n; ++t) {
        for (const std::vector<double>& v : x) speed[t] += (v[t + 1] - v[t]) * (v[t + 1] - v[t]);
        mean_speed += speed[t] / static_cast<double>(n - 1);
    }
    auto moving = [&](std::size_t P) {
        double m = 0.0;
        for (std::size_t t = 0; t + P + 1 < n; ++t) m += speed[t] + speed[t + P];
        return m / (2.0 * static_cast<double>(n - P - 1)) >= 0.25 * mean_speed;
    };
    std::vector<double> conf(hi + 2, -INFINITY);
    for (std::size_t P = lo - 1; P <= hi + 1; ++P) conf[P] = moving(P) ? confidence(P) : -INFINITY;
    std::size_t best = 0;
    // A maximum between two measured neighbours (not at the edge of the still frames).
    for (std::size_t P = lo; P <= hi; ++P)
        if (std::isfinite(conf[P - 1]) && std::isfinite(conf[P + 1]) && conf[P] > conf[P - 1] &&
            conf[P] >= conf[P + 1] && (best == 0 || conf[P] > conf[best]))
            best = P;
    if (best == 0) return result;
    double lag = static_cast<double>(best);
    const double b = conf[best];
    lag += parabola_vertex_offset(conf[best - 1], b, conf[best + 1]);
    result.frames = lag;
    result.seconds = lag / rate;
    result.confidence = std::clamp(b, -1.0, 1.0);
    result.found = result.confidence >= params.min_confidence;
    result.closing = true;
    return result;
}

}  // namespace warp
