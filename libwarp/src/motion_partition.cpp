#include "warp/motion_partition.hpp"

#include <algorithm>
#include <cmath>

namespace warp {

PoseDistance::PoseDistance(const Track& curves, const std::vector<std::size_t>& channels,
                           const std::vector<double>& scale)
    : frames_(curves.frames()) {
    for (std::size_t c : channels) {
        std::vector<float> v(curves.channels[c].begin(), curves.channels[c].end());
        const double s = scale[c];
        for (float& f : v) f = static_cast<float>(f / s);
        x_.push_back(std::move(v));
    }
}

double PoseDistance::mismatch(std::size_t a, std::size_t b, std::size_t radius) const {
    const long r = static_cast<long>(radius), n = static_cast<long>(frames_);
    const long la = static_cast<long>(a), lb = static_cast<long>(b);
    const long lo = std::max({-r, -la, -lb}), hi = std::min({r, n - la, n - lb});
    if (hi <= lo || x_.empty()) return x_.empty() ? 0.0 : std::numeric_limits<double>::infinity();
    double sum = 0.0;
    for (const std::vector<float>& x : x_)
        for (long i = lo; i < hi; ++i) {
            const double d = static_cast<double>(x[lb + i]) - x[la + i];
            sum += d * d;
        }
    return std::sqrt(sum / (static_cast<double>(hi - lo) * static_cast<double>(x_.size())));
}

double PoseJoinCost::cost(std::size_t from, std::size_t to, std::size_t) const {
    if (to < first_ || from > last_) return std::numeric_limits<double>::infinity();
    return distance_.mismatch(from, to, radius_);
}

std::vector<double> PoseDistance::squared_mismatch_at_lag(std::size_t lag, std::size_t radius) const {
    const std::size_t n = frames_;
    std::vector<double> out(n, std::numeric_limits<double>::infinity());
    if (lag >= n || x_.empty()) return out;
    // Prefix sums of the per-frame squared difference: O(n x channels) per lag. Summed one
    // channel at a time over all frames (each curve read in order, not 60-180 arrays strided
    // frame by frame); each frame still adds its channels in channel order, so the same values.
    std::vector<double> e(n - lag, 0.0);
    for (const std::vector<float>& x : x_)
        for (std::size_t t = 0; t + lag < n; ++t) {
            const double v = static_cast<double>(x[t + lag]) - x[t];
            e[t] += v * v;
        }
    std::vector<double> prefix(n - lag + 1, 0.0);
    for (std::size_t t = 0; t + lag < n; ++t) prefix[t + 1] = prefix[t] + e[t];
    const double norm = 1.0 / (2.0 * static_cast<double>(radius) * static_cast<double>(x_.size()));
    for (std::size_t a = radius; a + lag + radius <= n; ++a) out[a] = (prefix[a + radius] - prefix[a - radius]) * norm;
    return out;
}

PhaseMatchedPartition phase_matched_partition(const PoseDistance& distance, double cycle_frames,
                                              const PhaseMatchParams& params) {
    PhaseMatchedPartition out;
    const std::size_t n = distance.frames();
    const double c = std::max(4.0, cycle_frames);
    const long nominal = std::lround(c);
    const long spread = std::max(1L, std::lround(params.search_fraction * c));
    const std::size_t lmin = static_cast<std::size_t>(std::max(4L, nominal - spread));
    const std::size_t lmax = static_cast<std::size_t>(std::max<long>(static_cast<long>(lmin), nominal + spread));
    std::size_t r = std::max<std::size_t>(2, params.radius);
    // Bounds lie in [first, n - first]: every fold has its frames, and none is in a continuation.
    const std::size_t margin = params.continued > 0 ? params.continued + 1 : 0;
    if (n < lmin + 2 * std::max(r, margin)) r = n >= lmin + 4 && margin == 0 ? (n - lmin) / 2 : 0;
    if (r < 2) {
        out.partition = make_partition_from_bounds({0, n}, 0);
        out.seam_mismatch.assign(1, std::numeric_limits<double>::infinity());
        return out;
    }

    const std::size_t lags = lmax - lmin + 1;
    std::vector<std::vector<double>> sq(lags);
    for (std::size_t k = 0; k < lags; ++k) sq[k] = distance.squared_mismatch_at_lag(lmin + k, r);

    // A window is worth having when its seam is within twice the clip's typical best seam (the
    // median over frames of the best match at any searched length): the chain of bounds
    // maximises the sum of (threshold^2 - seam^2), so clean cycles are all kept and a start-up,
    // a stop or a stumble at either end is left to the edge windows rather than bought at the
    // price of bounds off the phase.
    const std::size_t first = std::max(r, margin);
    std::vector<double> best_seam;
    for (std::size_t a = first; a + first <= n; ++a) {
        double m = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < lags; ++k) m = std::min(m, sq[k][a]);
        if (std::isfinite(m)) best_seam.push_back(m);
    }
    if (best_seam.empty()) {
        out.partition = make_partition_from_bounds({0, n}, 0);
        out.seam_mismatch.assign(1, std::numeric_limits<double>::infinity());
        return out;
    }
    std::nth_element(best_seam.begin(), best_seam.begin() + static_cast<long>(best_seam.size() / 2), best_seam.end());
    const double threshold_sq = 4.0 * best_seam[best_seam.size() / 2];

    // value[b]: the best chain of bounds ending at b (at least one window); bounds lie in
    // [r, n - r] so that every fold has its frames.
    const double none = -std::numeric_limits<double>::infinity();
    std::vector<double> value(n + 1, none);
    std::vector<long> prev(n + 1, -1);
    for (std::size_t b = first; b + first <= n; ++b) {
        const double start = std::max(0.0, value[b]);  // a chain may also start at b
        for (std::size_t k = 0; k < lags; ++k) {
            const std::size_t e = b + lmin + k;
            if (e + first > n || !std::isfinite(sq[k][b])) continue;
            const double v = start + threshold_sq - sq[k][b];
            if (v > value[e]) {
                value[e] = v;
                prev[e] = value[b] > 0.0 ? static_cast<long>(b) : -static_cast<long>(b) - 2;
            }
        }
    }
    long end = -1;
    for (std::size_t b = first; b + first <= n; ++b)
        if (value[b] > none && (end < 0 || value[b] > value[end])) end = static_cast<long>(b);
    if (end < 0) {
        out.partition = make_partition_from_bounds({0, n}, 0);
        out.seam_mismatch.assign(1, std::numeric_limits<double>::infinity());
        return out;
    }
    // prev >= 0: the previous bound; <= -2: the chain started at bound -(prev + 2).
    std::vector<std::size_t> inner{static_cast<std::size_t>(end)};
    for (long b = end; prev[b] != -1;) {
        const long p = prev[b];
        if (p >= 0) {
            inner.push_back(static_cast<std::size_t>(p));
            b = p;
        } else {
            inner.push_back(static_cast<std::size_t>(-p - 2));
            break;
        }
    }
    std::reverse(inner.begin(), inner.end());

    Partition& p = out.partition;
    p.bounds.push_back(0);
    p.bounds.insert(p.bounds.end(), inner.begin(), inner.end());
    p.bounds.push_back(n);
    const std::size_t J = p.bounds.size() - 1;
    p.radii.assign(J + 1, 0);
    for (std::size_t j = 1; j < J; ++j) {
        // An edge window has no fold at its outer end, so an inner bound may use all of it.
        const std::size_t left = j == 1 ? p.length(0) : p.length(j - 1) / 2;
        const std::size_t right = j + 1 == J ? p.length(J - 1) : p.length(j) / 2;
        p.radii[j] = std::min({r, left, right});
    }
    out.seam_mismatch.assign(J, std::numeric_limits<double>::infinity());
    for (std::size_t j = 1; j + 1 < J; ++j) out.seam_mismatch[j] = distance.mismatch(p.begin(j), p.end(j), r);
    return out;
}

}  // namespace warp
