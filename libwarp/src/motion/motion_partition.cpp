#include "motion/motion_partition.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/parallel_for.hpp"
#include "core/squared_sum_lanes.hpp"

namespace warp {

PoseDistance::PoseDistance(const Track& curves, const std::vector<std::size_t>& channels,
                           const std::vector<double>& scale, unsigned threads)
    : x_(channels.size()), frames_(curves.frames()), threads_(std::max(1u, threads)) {
    parallel_for(channels.size(), threads_, [&](std::size_t k, std::size_t) {
        const std::size_t c = channels[k];
        std::vector<float> v(curves.channels[c].begin(), curves.channels[c].end());
        const double s = scale[c];
        for (float& f : v) f = static_cast<float>(f / s);
        x_[k] = std::move(v);
    });
}

namespace {

// [0, count) in `parts` runs of about equal length, at least `least` items each: the runs'
// bounds (parts + 1 of them, fewer runs when count is small).
std::vector<std::size_t> runs(std::size_t count, unsigned parts, std::size_t least) {
    const std::size_t k =
        std::max<std::size_t>(1, std::min<std::size_t>(parts, count / std::max<std::size_t>(1, least)));
    std::vector<std::size_t> bounds(k + 1);
    for (std::size_t i = 0; i <= k; ++i) bounds[i] = count * i / k;
    return bounds;
}

}  // namespace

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

constexpr std::size_t kLanes = SquaredSumLanes::kLanes;

void PoseDistance::mismatch_at_landings(double* out, std::size_t a, std::size_t b_first, std::size_t count,
                                        std::size_t radius) const {
    const long r = static_cast<long>(radius), n = static_cast<long>(frames_), la = static_cast<long>(a);
    std::size_t k = 0;
    while (k < count) {
        const std::size_t b = b_first + k;
        // Landings with `radius` frames on both sides share mismatch's span [lo, hi).
        if (count - k < kLanes || x_.empty() || b < radius || b + (kLanes - 1) + radius > frames_) {
            out[k] = mismatch(a, b, radius);
            ++k;
            continue;
        }
        const long lo = std::max(-r, -la), hi = std::min(r, n - la);
        if (hi <= lo) {
            for (std::size_t l = 0; l < kLanes; ++l) out[k + l] = std::numeric_limits<double>::infinity();
            k += kLanes;
            continue;
        }
        SquaredSumLanes sums;
        for (const std::vector<float>& x : x_) {
            const float* from = x.data() + a;
            const float* to = x.data() + b;
            for (long i = lo; i < hi; ++i) {
                const double f = from[i];
                Double2 d0, d1, d2, d3;
                load4(d0, d1, to + i);
                load4(d2, d3, to + i + 4);
                d0 -= f;
                d1 -= f;
                d2 -= f;
                d3 -= f;
                sums.add(d0, d1, d2, d3);
            }
        }
        const double count_terms = static_cast<double>(hi - lo) * static_cast<double>(x_.size());
        for (std::size_t l = 0; l < kLanes; ++l) out[k + l] = std::sqrt(sums.lane(l) / count_terms);
        k += kLanes;
    }
}

std::vector<double> PoseDistance::mismatches(const std::vector<std::size_t>& a,
                                             const std::vector<std::size_t>& b, std::size_t radius) const {
    // Each pair's sum is its own (in lanes or not), so runs of pairs on threads give the same values.
    const std::vector<std::size_t> bounds = runs(a.size(), threads_, 256);
    std::vector<std::vector<double>> parts(bounds.size() - 1);
    parallel_for(parts.size(), threads_, [&](std::size_t i, std::size_t) {
        parts[i] = mismatches_in(a, b, bounds[i], bounds[i + 1], radius);
    });
    std::vector<double> out;
    out.reserve(a.size());
    for (const std::vector<double>& part : parts) out.insert(out.end(), part.begin(), part.end());
    return out;
}

// mismatches for the pairs [first, last).
std::vector<double> PoseDistance::mismatches_in(const std::vector<std::size_t>& a,
                                                const std::vector<std::size_t>& b, std::size_t first,
                                                std::size_t last, std::size_t radius) const {
    std::vector<double> out(last - first);
    const long r = static_cast<long>(radius);
    std::size_t k = 0;
    auto inside = [&](std::size_t f) { return f >= radius && f + radius <= frames_; };
    const std::size_t* const pa_all = a.data() + first;
    const std::size_t* const pb_all = b.data() + first;
    const std::size_t count = last - first;
    while (k < count) {
        bool lanes = !x_.empty() && radius > 0 && count - k >= kLanes;
        for (std::size_t l = 0; lanes && l < kLanes; ++l)
            lanes = inside(pa_all[k + l]) && inside(pb_all[k + l]);
        if (!lanes) {
            out[k] = mismatch(pa_all[k], pb_all[k], radius);
            ++k;
            continue;
        }
        // Every pair has the whole span [-radius, radius): frame f + i is xi[f - radius], i + radius = j.
        std::size_t pa[kLanes], pb[kLanes];
        for (std::size_t l = 0; l < kLanes; ++l) {
            pa[l] = pa_all[k + l] - radius;
            pb[l] = pb_all[k + l] - radius;
        }
        SquaredSumLanes sums;
        for (const std::vector<float>& x : x_) {
            for (long j = 0; j < 2 * r; ++j) {
                const float* xi = x.data() + j;
                const Double2 d0 = Double2{xi[pb[0]], xi[pb[1]]} - Double2{xi[pa[0]], xi[pa[1]]};
                const Double2 d1 = Double2{xi[pb[2]], xi[pb[3]]} - Double2{xi[pa[2]], xi[pa[3]]};
                const Double2 d2 = Double2{xi[pb[4]], xi[pb[5]]} - Double2{xi[pa[4]], xi[pa[5]]};
                const Double2 d3 = Double2{xi[pb[6]], xi[pb[7]]} - Double2{xi[pa[6]], xi[pa[7]]};
                sums.add(d0, d1, d2, d3);
            }
        }
        const double count_terms = static_cast<double>(2 * r) * static_cast<double>(x_.size());
        for (std::size_t l = 0; l < kLanes; ++l) out[k + l] = std::sqrt(sums.lane(l) / count_terms);
        k += kLanes;
    }
    return out;
}

double PoseJoinCost::cost(std::size_t from, std::size_t to, std::size_t) const {
    if (barred(from, to)) return std::numeric_limits<double>::infinity();
    const std::size_t r = radius_;
    std::lock_guard<std::mutex> lock(known_mutex_);
    if (known_count_ > 0 && from == known_from_ && to >= known_to_ && to - known_to_ < known_count_)
        return known_[to - known_to_];
    // Landings with the whole span on both sides go in lanes: this one and the kLandings - 1
    // before it (or the nearest block of lanes that holds it).
    if (!in_lanes(to)) return distance_.mismatch(from, to, r);
    const std::size_t start = block_start(to >= r + kLandings - 1 ? to - (kLandings - 1) : r);
    distance_.mismatch_at_landings(known_, from, start, kLandings, r);
    known_from_ = from;
    known_to_ = start;
    known_count_ = kLandings;
    return known_[to - start];
}

void PoseJoinCost::costs(std::size_t from, std::size_t to_first, std::size_t count, std::size_t,
                         double* out) const {
    // Landings before first_ (or a jump from beyond last_) cost infinity, as in cost(); the rest
    // are mismatch(from, to, radius_), which mismatch_at_landings gives for any landing (in lanes
    // where the whole span exists, one by one elsewhere), as cost() does.
    std::size_t k = 0;
    for (; k < count && barred(from, to_first + k); ++k) out[k] = std::numeric_limits<double>::infinity();
    while (k < count) {
        const std::size_t to = to_first + k;
        if (!in_lanes(to)) {
            out[k++] = distance_.mismatch(from, to, radius_);
            continue;
        }
        // A whole block of lanes from `to` (or the last one that fits), as few landings as
        // a run asks for would go one by one.
        const std::size_t start = block_start(to);
        double block[kLandings];
        distance_.mismatch_at_landings(block, from, start, kLandings, radius_);
        for (; k < count && to_first + k < start + kLandings; ++k) out[k] = block[to_first + k - start];
    }
}

std::vector<double> PoseDistance::squared_mismatch_at_lag(std::size_t lag, std::size_t radius) const {
    return std::move(squared_mismatch_at_lags(lag, 1, radius).front());
}

std::vector<std::vector<double>> PoseDistance::squared_mismatch_at_lags(std::size_t lag_first,
                                                                        std::size_t count,
                                                                        std::size_t radius) const {
    const std::size_t n = frames_;
    std::vector<std::vector<double>> out(count);
    // Prefix sums of the per-frame squared difference: O(n x channels) per lag. Each frame adds
    // its channels in channel order, as one lag alone would; the frames go in blocks that stay
    // in the cache while every curve and every lag passes over them (one pass over the curves
    // for all lags, not one per lag with a frame array far larger than the cache).
    constexpr std::size_t kBlock = 512;
    std::vector<std::vector<double>> prefix(count);
    for (std::size_t k = 0; k < count; ++k) {
        out[k].assign(n, std::numeric_limits<double>::infinity());
        const std::size_t lag = lag_first + k;
        if (lag < n && !x_.empty()) prefix[k].assign(n - lag + 1, 0.0);
    }
    // Each frame's squared difference (summed over the channels) goes to prefix[k][t + 1], the
    // blocks on threads (each frame's sum is its own); the prefix sums then run in frame order,
    // pk[t + 1] = pk[t] + e[t] as one pass would add them.
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    const std::vector<std::size_t> bounds = runs(blocks, threads_, 16);
    parallel_for(bounds.size() - 1, threads_, [&](std::size_t part, std::size_t) {
        std::vector<double> e(count * kBlock);
        for (std::size_t block = bounds[part]; block < bounds[part + 1]; ++block) {
            const std::size_t t0 = block * kBlock, t1 = std::min(n, t0 + kBlock);
            std::fill(e.begin(), e.end(), 0.0);
            for (const std::vector<float>& x : x_)
                for (std::size_t k = 0; k < count; ++k) {
                    const std::size_t lag = lag_first + k;
                    if (lag >= n) continue;
                    double* ek = e.data() + k * kBlock;
                    const std::size_t end = std::min(t1, n - lag);
                    for (std::size_t t = t0; t < end; ++t) {
                        const double v = static_cast<double>(x[t + lag]) - x[t];
                        ek[t - t0] += v * v;
                    }
                }
            for (std::size_t k = 0; k < count; ++k) {
                if (prefix[k].empty()) continue;
                const std::size_t end = std::min(t1, n - (lag_first + k));
                std::copy(e.data() + k * kBlock, e.data() + k * kBlock + (end > t0 ? end - t0 : 0),
                          prefix[k].data() + t0 + 1);
            }
        }
    });
    for (std::size_t k = 0; k < count; ++k) {
        double* pk = prefix[k].data();
        for (std::size_t t = 0; t + 1 < prefix[k].size(); ++t) pk[t + 1] = pk[t] + pk[t + 1];
    }
    for (std::size_t k = 0; k < count; ++k) {
        if (prefix[k].empty()) continue;
        const std::size_t lag = lag_first + k;
        const double norm = 1.0 / (2.0 * static_cast<double>(radius) * static_cast<double>(x_.size()));
        const double* pk = prefix[k].data();
        for (std::size_t a = radius; a + lag + radius <= n; ++a)
            out[k][a] = (pk[a + radius] - pk[a - radius]) * norm;
    }
    return out;
}

namespace {

// One window over the whole clip (no seam).
PhaseMatchedPartition whole_clip(std::size_t n) {
    PhaseMatchedPartition out;
    out.partition = make_partition_from_bounds({0, n}, 0);
    out.seam_mismatch.assign(1, std::numeric_limits<double>::infinity());
    return out;
}

// A window is worth having when its seam is within twice the clip's typical best seam (the
// median over frames of the best match at any searched length): the chain of bounds maximises
// the sum of (threshold^2 - seam^2), so clean cycles are all kept and a start-up, a stop or a
// stumble at either end is left to the edge windows rather than bought at the price of bounds
// off the phase. Returns threshold^2, or -1 when no bound in [first, n - first] has a seam.
double seam_threshold_sq(const std::vector<std::vector<double>>& sq, std::size_t first, std::size_t n) {
    std::vector<double> best_seam;
    for (std::size_t a = first; a + first <= n; ++a) {
        double m = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < sq.size(); ++k) m = std::min(m, sq[k][a]);
        if (std::isfinite(m)) best_seam.push_back(m);
    }
    if (best_seam.empty()) return -1.0;
    std::nth_element(best_seam.begin(), best_seam.begin() + static_cast<long>(best_seam.size() / 2),
                     best_seam.end());
    return 4.0 * best_seam[best_seam.size() / 2];
}

// The inner bounds of the best chain (empty: none). value[b]: the best chain of bounds ending
// at b (at least one window); bounds lie in [first, n - first] so that every fold has its
// frames. sq[k]: the squared seams of windows lmin + k long.
std::vector<std::size_t> best_bound_chain(const std::vector<std::vector<double>>& sq, std::size_t first,
                                          std::size_t n, std::size_t lmin, double threshold_sq) {
    const std::size_t lags = sq.size();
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
    if (end < 0) return {};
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
    return inner;
}

// The partition of [0, n) with these inner bounds, fold radii up to r, and its windows' seams.
PhaseMatchedPartition partition_at(const PoseDistance& distance, const std::vector<std::size_t>& inner,
                                   std::size_t n, std::size_t r) {
    PhaseMatchedPartition out;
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
    std::vector<std::size_t> begins, ends;
    for (std::size_t j = 1; j + 1 < J; ++j) {
        begins.push_back(p.begin(j));
        ends.push_back(p.end(j));
    }
    const std::vector<double> seams = distance.mismatches(begins, ends, r);
    std::copy(seams.begin(), seams.end(), out.seam_mismatch.begin() + (J > 2 ? 1 : 0));
    return out;
}

}  // namespace

PhaseMatchedPartition phase_matched_partition(const PoseDistance& distance, double cycle_frames,
                                              const PhaseMatchParams& params) {
    const std::size_t n = distance.frames();
    const double c = std::max(4.0, cycle_frames);
    const long nominal = std::lround(c);
    const long spread = std::max(1L, std::lround(params.search_fraction * c));
    const std::size_t lmin = static_cast<std::size_t>(std::max(4L, nominal - spread));
    const std::size_t lmax =
        static_cast<std::size_t>(std::max<long>(static_cast<long>(lmin), nominal + spread));
    std::size_t r = std::max<std::size_t>(2, params.radius);
    // Bounds lie in [first, n - first]: every fold has its frames, and none is in a continuation.
    const std::size_t margin = params.continued > 0 ? params.continued + 1 : 0;
    if (n < lmin + 2 * std::max(r, margin)) r = n >= lmin + 4 && margin == 0 ? (n - lmin) / 2 : 0;
    if (r < 2) return whole_clip(n);
    const std::size_t lags = lmax - lmin + 1;
    const std::vector<std::vector<double>> sq = distance.squared_mismatch_at_lags(lmin, lags, r);
    const std::size_t first = std::max(r, margin);
    const double threshold_sq = seam_threshold_sq(sq, first, n);
    if (threshold_sq < 0.0) return whole_clip(n);
    const std::vector<std::size_t> inner = best_bound_chain(sq, first, n, lmin, threshold_sq);
    if (inner.empty()) return whole_clip(n);
    return partition_at(distance, inner, n, r);
}

}  // namespace warp
