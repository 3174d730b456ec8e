#include "warp/cycle.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "warp/dct4.hpp"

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

Cycle detect_cycle(const float* x, std::size_t n, double rate, const CycleParams& params) {
    Cycle result;
    if (n < 4 || !(rate > 0)) return result;
    const std::vector<double> rho = autocorrelation(x, n);
    if (rho[0] == 0.0) return result;  // constant curve
    // The window's own autocorrelation: dividing by it undoes the Hann taper's decay, so the
    // confidence of a perfectly periodic curve is 1 at every multiple of its period.
    std::vector<double> w = hann(n);
    std::vector<double> taper = raw_autocorrelation(w);

    const std::size_t lo = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(params.min_seconds * rate)));
    // At least two cycles must fit for a lag to be measured.
    const std::size_t hi = std::min<std::size_t>(n / 2, static_cast<std::size_t>(std::ceil(params.max_seconds * rate)));
    std::size_t best = 0;
    for (std::size_t i = std::max<std::size_t>(lo, 1); i + 1 < n && i <= hi; ++i) {
        if (rho[i] > rho[i - 1] && rho[i] >= rho[i + 1] && (best == 0 || rho[i] > rho[best])) best = i;
    }
    if (best == 0) return result;
    double lag = static_cast<double>(best);
    const double a = rho[best - 1], b = rho[best], c = rho[best + 1];
    const double denom = a - 2.0 * b + c;
    if (std::abs(denom) > 1e-12) lag += std::clamp(0.5 * (a - c) / denom, -0.5, 0.5);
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

}  // namespace warp
