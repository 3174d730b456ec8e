#include "warp/planner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "warp/error.hpp"

#include "core/parallel_for.hpp"

namespace warp {

namespace {

// Where the output should have reached at each input bound, so that the stretch lands in
// the cheap windows: protected runs advance exactly their own length (they are copied once)
// and sit centred on where the map sends them; the free windows between two protected runs
// share the difference in proportion to their stretchability and to the map's local rate.
std::vector<double> target_positions(const Partition& p, const std::vector<double>& cost,
                                     const std::vector<bool>& is_protected, const std::vector<double>& mapped,
                                     std::size_t recovery) {
    const std::size_t J = p.window_count();
    std::vector<double> target(J + 1, 0.0);
    target[0] = 0.0;
    target[J] = mapped[J];

    // Pin every protected run [s, e): its centre goes where the map sends it.
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    for (std::size_t j = 0; j < J;) {
        if (!is_protected[j]) {
            ++j;
            continue;
        }
        std::size_t e = j;
        while (e < J && is_protected[e]) ++e;
        runs.push_back({j, e});
        j = e;
    }
    std::vector<bool> pinned(J + 1, false);
    pinned[0] = pinned[J] = true;
    for (auto [s, e] : runs) {
        const double length = static_cast<double>(p.bounds[e] - p.bounds[s]);
        double start = 0.5 * (mapped[s] + mapped[e]) - 0.5 * length;
        if (s == 0) start = 0.0;                 // the first window starts the output
        if (e == J) start = mapped[J] - length;  // the last one ends it
        for (std::size_t j = s; j <= e; ++j) {
            target[j] = start + static_cast<double>(p.bounds[j] - p.bounds[s]);
            pinned[j] = true;
        }
    }

    // Inside each free span the target follows the map; the offsets that pinning put at the
    // span's two ends are blended across it in proportion to each window's stretchability,
    // so cheap windows absorb what the protected ones could not take.
    for (std::size_t s = 0; s < J;) {
        std::size_t e = s + 1;
        while (e < J && !pinned[e]) ++e;
        const double offset_s = target[s] - mapped[s], offset_e = target[e] - mapped[e];
        if (recovery > 0) {
            const double tau = static_cast<double>(recovery);
            for (std::size_t j = s + 1; j < e; ++j) {
                const double ds = static_cast<double>(p.bounds[j] - p.bounds[s]);
                const double de = static_cast<double>(p.bounds[e] - p.bounds[j]);
                target[j] = mapped[j] + offset_s * std::exp(-ds / tau) + offset_e * std::exp(-de / tau);
            }
            s = e;
            continue;
        }
        double total = 0.0;
        for (std::size_t j = s; j < e; ++j)
            total += is_protected[j] ? 0.0 : std::max(1e-6, 1.0 - cost[j]) * static_cast<double>(p.length(j));
        double acc = 0.0;
        for (std::size_t j = s; j + 1 < e; ++j) {
            acc += is_protected[j] ? 0.0 : std::max(1e-6, 1.0 - cost[j]) * static_cast<double>(p.length(j));
            const double blend = total > 0.0 ? acc / total : 0.0;
            target[j + 1] = mapped[j + 1] + offset_s + (offset_e - offset_s) * blend;
        }
        s = e;
    }
    return target;
}

std::size_t radius_at(const Partition& p, std::size_t input_frame, std::size_t fallback) {
    auto it = std::lower_bound(p.bounds.begin(), p.bounds.end(), input_frame);
    if (it != p.bounds.end() && *it == input_frame) return p.radii[it - p.bounds.begin()];
    return fallback;
}

// Consecutive output windows that are neighbours in the input become one segment.
void merge_contiguous(Plan& plan) {
    std::vector<OutputWindow> merged;
    for (const OutputWindow& s : plan.windows) {
        if (!merged.empty() && merged.back().in_begin + merged.back().length == s.in_begin)
            merged.back().length += s.length;
        else
            merged.push_back(s);
    }
    plan.windows = std::move(merged);
}

// Of radius r, r/2 and r/4, the one whose join from `from` to `to` costs least per sqrt(radius)
// (a join that drifts apart, as in a chirp, gets a short fold; a steady one the longest); a
// shorter one only where its join costs under short_max (PlannerParams::short_fold_max_cost).
std::size_t shortest_clean_radius(const JoinCostModel& join, std::size_t from, std::size_t to, std::size_t r,
                                  double short_max) {
    if (r < 16) return r;
    double best = INFINITY;
    std::size_t pick = r;
    for (std::size_t q = r; q >= r / 4 && q >= 8; q /= 2) {
        const double raw = join.fold_cost(from, to, q);
        if (q != r && raw >= short_max) continue;
        const double c = raw / std::sqrt(static_cast<double>(q));
        if (c < best) {
            best = c;
            pick = q;
        }
    }
    return pick;
}

// Give every output bound a radius both neighbours can carry and the input has data for
// (choose: of those, the one shortest_clean_radius picks).
void assign_radii(Plan& plan, const Partition& p, const PlannerParams& params, bool choose) {
    const std::size_t jump_radius = params.jump_radius;
    const std::size_t K = plan.windows.size();
    std::size_t typical = 0;
    for (std::size_t r : p.radii) typical = std::max(typical, r);
    plan.radii.assign(K + 1, 0);
    for (std::size_t k = 1; k < K; ++k) {
        const OutputWindow& a = plan.windows[k - 1];
        const OutputWindow& b = plan.windows[k];
        const std::size_t a_end = a.in_begin + a.length;
        std::size_t r = jump_radius > 0
                            ? jump_radius
                            : std::min(radius_at(p, a_end, typical), radius_at(p, b.in_begin, typical));
        const bool whole_a = params.whole_edge_folds && k == 1,
                   whole_b = params.whole_edge_folds && k + 1 == K;
        r = std::min({r, whole_a ? a.length : a.length / 2, whole_b ? b.length : b.length / 2, b.in_begin,
                      plan.input_frames - a_end});
        if (jump_radius > 0 && params.join_cost && choose)
            r = shortest_clean_radius(*params.join_cost, a_end, b.in_begin, r, params.short_fold_max_cost);
        plan.radii[k] = r;
    }
}

// Sub-sample landing (PlannerParams::subsample_joins), jump by jump in output order: the lag at
// which window k best continues window k-1 (itself read at its own offset) is the minimum of the
// parabola through the join cost at the best whole lag and its two neighbours; window k reads
// from there, its start moved by the whole part (its length, hence the output's, unchanged) and
// the rest kept as its offset. Its fold radius is chosen here too (assign_radii left the
// longest that fits), on the phase-aligned costs. A window `eligible` rejects (protected or
// noise-like), or with no clear minimum, stays where it is and reads whole samples.
// The join cost of window k-1's end `from` against window k's start moved by d frames (the
// lags d in [lo_d, hi_d] keep the compared stretch inside the input), and the walk downhill
// to the nearest minimum.
struct LagProbe {
    struct Valley {
        long d;
        double cm, c0, cp;  // the costs at d - 1, d, d + 1
        bool ok;            // a minimum (c0 no higher than either neighbour)
    };

    const JoinCostModel& join;
    std::size_t from, to;
    long lo_d, hi_d;
    std::size_t lag_h;  // the radius the lags are compared over

    double at(long d, std::size_t h) const {
        return join.cost(from, static_cast<std::size_t>(static_cast<long>(to) + d), h);
    }
    double fold_at(long d, std::size_t h) const {
        return join.fold_cost(from, static_cast<std::size_t>(static_cast<long>(to) + d), h);
    }

    Valley descend(long start, long limit) const {
        Valley v{std::clamp(start, lo_d, hi_d), 0, 0, 0, false};
        v.c0 = at(v.d, lag_h);
        v.cm = at(v.d - 1, lag_h);
        v.cp = at(v.d + 1, lag_h);
        while (v.cm < v.c0 && v.d > std::max(lo_d, start - limit)) {
            --v.d;
            v.cp = v.c0;
            v.c0 = v.cm;
            v.cm = at(v.d - 1, lag_h);
        }
        while (v.cp < v.c0 && v.d < std::min(hi_d, start + limit)) {
            ++v.d;
            v.cm = v.c0;
            v.c0 = v.cp;
            v.cp = at(v.d + 1, lag_h);
        }
        v.ok = v.c0 <= v.cm && v.c0 <= v.cp;
        return v;
    }

    // The fold: of rmax down to rmax/16, the radius whose join at lag d costs least per
    // sqrt(radius) (phase-aligned joins of a chirp still drift apart away from the join); a
    // shorter one only where its join at d costs under short_max. The short one is judged on
    // its cost at d itself: the parabola's minimum between lags falls to 0 on short folds,
    // whose costs change steeply from lag to lag, so it would pick them where nothing matches.
    std::size_t fold_radius(long d, std::size_t rmax, double short_max) const {
        std::size_t q_pick = rmax;
        double best_score = INFINITY;
        for (std::size_t q = rmax; q >= rmax / 16 && q >= 8; q /= 2) {
            const double qm = fold_at(d - 1, q), q0 = fold_at(d, q), qp = fold_at(d + 1, q);
            if (q != rmax && q0 >= short_max) continue;
            const double qc = qm + qp - 2.0 * q0;
            const double value = qc > 0.0 ? std::max(0.0, q0 - (qm - qp) * (qm - qp) / (8.0 * qc)) : q0;
            const double score = value / std::sqrt(static_cast<double>(q));
            if (score < best_score) {
                best_score = score;
                q_pick = q;
            }
            if (rmax < 16) break;
        }
        return q_pick;
    }
};

// Sub-sample landing (PlannerParams::subsample_joins), jump by jump in output order: the lag at
// which window k best continues window k-1 (itself read at its own offset) is the minimum of the
// parabola through the join cost at the best whole lag and its two neighbours; window k reads
// from there, its start moved by the whole part (its length, hence the output's, unchanged) and
// the rest kept as its offset. Its fold radius is chosen here too (assign_radii left the
// longest that fits), on the phase-aligned costs. A window `eligible` rejects (protected or
// noise-like), or with no clear minimum, stays where it is and reads whole samples.
template <class Eligible>
void align_subsample(Plan& plan, const PlannerParams& params, Eligible eligible) {
    const JoinCostModel& join = *params.join_cost;
    const long reach = static_cast<long>(params.subsample_reach);
    long drift = 0;  // how far window k-1 was moved from the planner's place
    for (std::size_t k = 1; k < plan.windows.size(); ++k) {
        OutputWindow& s = plan.windows[k];
        const OutputWindow& prev = plan.windows[k - 1];
        const std::size_t rmax = plan.radii[k];
        const std::size_t from = prev.in_begin + prev.length;
        s.offset = 0.0;
        const long carried = drift;
        drift = 0;
        if (rmax < 8 || !eligible(k) || s.in_begin < 4 || s.in_begin + 4 >= plan.input_frames) {
            plan.radii[k] = shortest_clean_radius(join, from, s.in_begin, rmax, params.short_fold_max_cost);
            continue;
        }
        // The minimum of the join cost (over +-jump_radius) nearest the planner's lag, i.e. where
        // window k continues the drift the windows before it carry (window k-1 reads `drift`
        // frames away from the planner's place; a run of windows each a little off whole
        // periods drifts steadily): downhill from there. Where the drift has grown past `reach`,
        // the minimum nearest the planner's own place is taken if one is within reach (so the
        // drift, a timing error, comes back by a whole period).
        const LagProbe probe{join,
                             from,
                             s.in_begin,
                             -static_cast<long>(s.in_begin) + 1,
                             static_cast<long>(plan.input_frames - s.in_begin) - 2,
                             params.jump_radius};
        // The last window (the input's end, where the next section goes on) is never moved, so
        // the drift must come back to zero before it: a quarter frame per jump at most.
        const double bound = 0.25 * static_cast<double>(plan.windows.size() - 1 - k);
        LagProbe::Valley v = probe.descend(carried, reach);
        if (v.ok && static_cast<double>(std::abs(v.d)) > std::min(static_cast<double>(reach), bound)) {
            const LagProbe::Valley back = probe.descend(0, reach);
            if (back.ok && std::abs(back.d) < std::abs(v.d)) v = back;
        }
        const double curvature = v.cm + v.cp - 2.0 * v.c0;
        if (!(curvature > 0.0) || v.c0 > v.cm || v.c0 > v.cp) {  // no clear minimum: whole samples
            plan.radii[k] = shortest_clean_radius(join, from, s.in_begin, rmax, params.short_fold_max_cost);
            continue;
        }
        const double lag = std::clamp(
            static_cast<double>(v.d) + 0.5 * (v.cm - v.cp) / curvature + prev.offset, -bound, bound);
        plan.radii[k] = probe.fold_radius(v.d, rmax, params.short_fold_max_cost);
        const long whole = std::lround(lag);
        const long begin = static_cast<long>(s.in_begin) + whole;
        // The folds either side must still read inside the input.
        if (begin < static_cast<long>(plan.radii[k]) ||
            static_cast<std::size_t>(begin) + s.length + plan.radii[k + 1] > plan.input_frames)
            continue;
        drift = whole;
        s.in_begin = static_cast<std::size_t>(begin);
        s.offset = lag - static_cast<double>(whole);
        if (std::abs(s.offset) < 1e-3) s.offset = 0.0;
    }
}

// Moves of the jumps `ks` (window k starts earlier by its move) that add up to `delta` with the
// lowest total join cost; a move of 0 is always allowed, so jumps not needed for the sum go
// to their best nearby lag for free. Returns the part of delta it placed (all or nothing).
long choose_shifts(Plan& plan, const std::vector<std::size_t>& ks, long delta, const PlannerParams& params,
                   double& out) {
    const long W = static_cast<long>(std::min<std::size_t>(params.shift_frames, 127));
    const long lo = std::min(0L, delta) - W, hi = std::max(0L, delta) + W, width = hi - lo + 1;
    const std::size_t K = ks.size();
    std::vector<double> cost(static_cast<std::size_t>(width), INFINITY), next;
    std::vector<signed char> choice(K * static_cast<std::size_t>(width), 0);
    cost[static_cast<std::size_t>(-lo)] = 0.0;
    // Every jump's landing costs first (they do not depend on the choices), on the planner's
    // threads: c[d + W] for jump i is its cost when window ks[i] starts d frames earlier.
    const std::size_t C = static_cast<std::size_t>(2 * W + 1);
    std::vector<double> landing_costs(K * C);
    parallel_for(K, K >= 64 ? params.threads : 1, [&](std::size_t i, std::size_t) {
        const OutputWindow& prev = plan.windows[ks[i] - 1];
        const OutputWindow& s = plan.windows[ks[i]];
        const std::size_t from = prev.in_begin + prev.length;
        // The landings a move may make: the window starts d frames earlier (begin = in_begin - d)
        // and ends where it did, so it must start at or after frame 0 and keep 2 frames, and
        // end inside the input. A run of landings [first_to, last_to].
        const long in_begin = static_cast<long>(s.in_begin), length = static_cast<long>(s.length);
        const long first_to = std::max(0L, in_begin - W),
                   last_to = std::min(in_begin + W, in_begin + length - 2);
        double* c = landing_costs.data() + i * C;
        std::fill(c, c + C, INFINITY);
        if (last_to < first_to || s.in_begin + s.length > plan.input_frames) return;
        double lane[2 * 127 + 1];
        params.join_cost->costs(from, static_cast<std::size_t>(first_to),
                                static_cast<std::size_t>(last_to - first_to + 1), params.jump_radius, lane);
        for (long to = first_to; to <= last_to; ++to)
            c[static_cast<std::size_t>(in_begin - to + W)] = lane[to - first_to];
    });
    for (std::size_t i = 0; i < K; ++i) {
        const double* c = landing_costs.data() + i * C;
        next.assign(static_cast<std::size_t>(width), INFINITY);
        for (long sum = lo; sum <= hi; ++sum) {
            const double base = cost[static_cast<std::size_t>(sum - lo)];
            if (!std::isfinite(base)) continue;
            for (long d = -W; d <= W; ++d) {
                const long t = sum + d;
                if (t < lo || t > hi) continue;
                const double v = base + c[static_cast<std::size_t>(d + W)];
                if (v < next[static_cast<std::size_t>(t - lo)]) {
                    next[static_cast<std::size_t>(t - lo)] = v;
                    choice[i * static_cast<std::size_t>(width) + static_cast<std::size_t>(t - lo)] =
                        static_cast<signed char>(d);
                }
            }
        }
        cost.swap(next);
    }
    if (!std::isfinite(cost[static_cast<std::size_t>(delta - lo)])) return 0;
    long sum = delta;
    for (std::size_t i = K; i-- > 0;) {
        const long d = choice[i * static_cast<std::size_t>(width) + static_cast<std::size_t>(sum - lo)];
        OutputWindow& s = plan.windows[ks[i]];
        s.in_begin = static_cast<std::size_t>(static_cast<long>(s.in_begin) - d);
        s.length = static_cast<std::size_t>(static_cast<long>(s.length) + d);
        out += static_cast<double>(d);
        sum -= d;
    }
    return delta;
}

// Land a protected run (or the end) exactly on its target: the jumps of the free span just
// copied start earlier or later by delta frames in all. Noise-like jumps take what they can
// (up to `share` of their window); periodic ones share the rest evenly, as few frames each as
// possible, so every join stays close to a whole number of periods.
template <class CostOf>
void land_on_target(Plan& plan, std::size_t span_begin, long delta, const PlannerParams& params,
                    CostOf cost_of, double& out) {
    std::vector<std::size_t> noisy, periodic;
    for (std::size_t k = plan.windows.size(); k-- > std::max<std::size_t>(1, span_begin);) {
        if (!plan.is_jump(k)) continue;
        (cost_of(plan.windows[k].in_begin) >= params.free_shift_cost ? noisy : periodic).push_back(k);
    }
    // Moves window k's start by up to `want` (sign of delta) within its share; returns the move.
    auto move = [&](std::size_t k, long want) {
        OutputWindow& s = plan.windows[k];
        const long limit =
            std::max(1L, static_cast<long>(params.max_residual_share * static_cast<double>(s.length)));
        long d = std::clamp(want, -limit, limit);
        if (d > 0) d = std::min<long>(d, static_cast<long>(s.in_begin));
        if (d < 0) d = -std::min<long>(-d, static_cast<long>(s.length) - 2);
        s.in_begin = static_cast<std::size_t>(static_cast<long>(s.in_begin) - d);
        s.length = static_cast<std::size_t>(static_cast<long>(s.length) + d);
        out += static_cast<double>(d);
        return d;
    };
    for (std::size_t k : noisy) {
        if (delta == 0) break;
        delta -= move(k, delta);
    }
    std::reverse(periodic.begin(), periodic.end());
    if (params.join_cost && !periodic.empty()) delta -= choose_shifts(plan, periodic, delta, params, out);
    // Evenly over the periodic jumps, nearest the target first; repeated while it helps.
    while (delta != 0 && !periodic.empty()) {
        const long count = static_cast<long>(periodic.size());
        const long each = (std::abs(delta) + count - 1) / count;
        const long before = delta;
        for (std::size_t k : periodic) {
            if (delta == 0) break;
            delta -= move(k, delta > 0 ? std::min(each, delta) : std::max(-each, delta));
        }
        if (delta == before) break;
    }
}

std::size_t window_of(const Partition& p, std::size_t frame) {
    return static_cast<std::size_t>(std::upper_bound(p.bounds.begin(), p.bounds.end(), frame) -
                                    p.bounds.begin()) -
           1;
}

// Where the map sends every input bound, scaled so the last bound lands on output_frames.
std::vector<double> mapped_bounds(const Partition& input, const TimeMap& map, double rate,
                                  std::size_t output_frames) {
    const std::size_t J = input.window_count();
    const double scale = static_cast<double>(output_frames) / (map.output_seconds() * rate);
    std::vector<double> mapped(J + 1);
    for (std::size_t j = 0; j <= J; ++j)
        mapped[j] = map.output_of_input(static_cast<double>(input.bounds[j]) / rate) * rate * scale;
    mapped[J] = static_cast<double>(output_frames);
    return mapped;
}

// What plan_warp's error diffusion reads: the input, its costs, and where the output should be.
struct DiffusionInput {
    const Partition& input;
    const std::vector<double>& window_cost;
    const std::vector<bool>& is_protected;
    const std::vector<double>& mapped;  // where the map sends every input bound
    const std::vector<double>& target;  // where the output should have reached there
    const PlannerParams& params;
};

// Error diffusion: each free window is copied as often as brings the output closest to
// its target end; protected windows exactly once. With a choice reach, a jump that is due
// goes to the cheapest free window within that much timing error.
class ErrorDiffusion {
public:
    explicit ErrorDiffusion(const DiffusionInput& in) : in_(in), J_(in.input.window_count()) {
        plan_.input_frames = in.input.frames();
    }

    Plan run() {
        const std::vector<bool>& is_protected = in_.is_protected;
        const PlannerParams& params = in_.params;
        auto cost_of = [this](std::size_t frame) { return in_.window_cost[window_of(in_.input, frame)]; };
        const double reach = static_cast<double>(params.choice_frames);
        std::size_t span_begin = 0;  // output windows before this one are fixed (up to a protected run)
        for (std::size_t j = 0; j < J_;) {
            if (is_protected[j]) {
                if (params.recovery_frames > 0 && j > 0 && !is_protected[j - 1]) {
                    long delta = std::lround(in_.target[j] - out_);
                    if (params.land_whole_windows) delta = land_whole_windows(span_begin, delta);
                    land_on_target(plan_, span_begin, delta, params, cost_of, out_);
                }
                copy(j, 1);
                span_begin = plan_.windows.size();
                ++j;
            } else if (reach <= 0.0) {
                copy(j, copies_at(j, out_));
                ++j;
            } else {
                j = copy_to_next_jump(j, reach);
            }
        }
        return std::move(plan_);
    }

private:
    // A protected run (or the end) at least half a window off its target: the free span before
    // it holds a window too many or too few (the diffusion may stop short of the run by half a
    // window plus the choice reach). Taken up by moving the span's jumps a frame each, that
    // would put every one of those joins off its period; so whole windows are dropped or
    // repeated first, each the cheapest of the span's windows after which the output is
    // already off by more than half of it the same way. Returns what is left of delta.
    long land_whole_windows(std::size_t span_begin, long delta) {
        const Partition& input = in_.input;
        while (delta != 0 && span_begin < plan_.windows.size()) {
            double at = out_;  // where output window m ends, walking back from the span's end
            std::size_t pick = plan_.windows.size();
            double pick_cost = INFINITY;
            for (std::size_t m = plan_.windows.size(); m-- > span_begin;) {
                const OutputWindow& w = plan_.windows[m];
                const std::size_t j = window_of(input, w.in_begin);
                const double L = static_cast<double>(w.length);
                const double e = in_.target[j + 1] - at;  // > 0: the output is short there
                if (!(delta > 0 ? e > 0.5 * L : e < -0.5 * L)) break;
                if (L < 2.0 * static_cast<double>(std::abs(delta)) && in_.window_cost[j] < pick_cost) {
                    pick = m;
                    pick_cost = in_.window_cost[j];
                }
                at -= L;
            }
            if (pick == plan_.windows.size()) break;
            const OutputWindow w = plan_.windows[pick];
            const long L = static_cast<long>(w.length);
            if (delta > 0) {
                plan_.windows.insert(plan_.windows.begin() + static_cast<long>(pick) + 1, w);
                out_ += static_cast<double>(L);
                delta -= L;
            } else {
                plan_.windows.erase(plan_.windows.begin() + static_cast<long>(pick));
                out_ -= static_cast<double>(L);
                delta += L;
            }
        }
        return delta;
    }

    void copy(std::size_t j, long copies) {
        for (long c = 0; c < copies; ++c) {
            plan_.windows.push_back({in_.input.begin(j), in_.input.length(j)});
            out_ += static_cast<double>(in_.input.length(j));
        }
    }

    long copies_at(std::size_t j, double at) const {
        return std::max(0L, std::lround((in_.target[j + 1] - at) / static_cast<double>(in_.input.length(j))));
    }

    // Scan ahead from j while copying once keeps the output within reach of its target; every
    // window where a jump would help is a candidate, the cheapest wins (pick = J: none).
    // Returns where the scan stopped.
    std::size_t scan(std::size_t j, double reach_now, std::size_t& pick, double& pick_cost,
                     bool repeats_only) const {
        double at = out_;
        pick = J_;
        pick_cost = INFINITY;
        std::size_t i = j;
        for (; i < J_ && !in_.is_protected[i]; ++i) {
            const double L = static_cast<double>(in_.input.length(i));
            const double e = in_.target[i + 1] - (at + L);  // > 0: behind the target after one copy
            const bool useful = std::abs(e) > std::max(0.5 * L - reach_now, 0.25 * L);
            if (useful && !(repeats_only && e < 0.0) && in_.window_cost[i] < pick_cost) {
                pick = i;
                pick_cost = in_.window_cost[i];
            }
            const double due_drop = in_.params.due_drop_cost;
            if (due_drop > 0.0 && !repeats_only && e < -0.5 * L && in_.window_cost[i] <= due_drop) {
                pick = i;  // see PlannerParams::due_drop_cost
                pick_cost = in_.window_cost[i];
                return i + 1;
            }
            if (std::abs(e) > 0.5 * L + reach_now) break;  // must have jumped by here
            at += L;
        }
        return i;
    }

    // Copies the free windows from j up to the jump that is due and makes the jump; returns
    // the window after it (or where the scan stopped when no jump is due).
    std::size_t copy_to_next_jump(std::size_t j, double reach) {
        const PlannerParams& params = in_.params;
        std::size_t pick = J_;
        double pick_cost = INFINITY;
        std::size_t i = scan(j, reach, pick, pick_cost, false);
        const double wide = static_cast<double>(params.choice_wide_frames);
        if (wide > reach && pick != J_ && pick_cost > params.choice_cheap_cost) {
            // No clean repeat close by (a chirp: the window's whole-sample length fits its
            // period only here and there): look further for one. Repeats only: drops moved
            // that far measured worse on a chirp.
            std::size_t wide_pick = J_;
            double wide_cost = INFINITY;
            const std::size_t wide_i = scan(j, wide, wide_pick, wide_cost, true);
            if (wide_pick != J_ && wide_cost < pick_cost) {
                pick = wide_pick;
                pick_cost = wide_cost;
                i = wide_i;
            }
        }
        if (pick == J_) {  // no jump due before the next protected window (or the end)
            for (std::size_t k = j; k < i; ++k) copy(k, 1);
            return i;
        }
        for (std::size_t k = j; k < pick; ++k) copy(k, 1);
        jump_at(pick);
        return pick + 1;
    }

    void jump_at(std::size_t pick) {
        const PlannerParams& params = in_.params;
        const Partition& input = in_.input;
        long c = copies_at(pick, out_);
        if (c == 1) c = in_.target[pick + 1] - out_ > static_cast<double>(input.length(pick)) ? 2 : 0;
        // Replaying a stretch costs more than doubling one window where the map asks for less
        // than twice the length (a few windows doubled here and there, or a local catch-up
        // after a protected run); from 2 on, doubles come back to back and buzz.
        const bool many = c >= 2 && in_.mapped[pick + 1] - in_.mapped[pick] >=
                                        2.0 * static_cast<double>(input.length(pick));
        if (!(many && params.noise_repeat_frames > 0 && in_.window_cost[pick] >= params.free_shift_cost)) {
            copy(pick, c);
            return;
        }
        // Noise-like: repeating one short window back to back would buzz at its length;
        // replay the stretch of at least noise_repeat_frames that ends with it instead.
        copy(pick, 1);
        std::size_t g = pick;
        std::size_t group = input.length(pick);
        while (group < params.noise_repeat_frames && g > 1 && !in_.is_protected[g - 1])
            group += input.length(--g);
        if (group >= params.noise_repeat_frames) {
            while (in_.target[pick + 1] - out_ > 0.5 * static_cast<double>(group))
                for (std::size_t k = g; k <= pick; ++k) copy(k, 1);
        }  // else too close to a protected window: wait until a long enough stretch is behind
    }

    const DiffusionInput& in_;
    std::size_t J_;
    Plan plan_;
    double out_ = 0.0;  // output frames planned so far
};

// With a known period, lengthens or shortens the cheapest jumps one frame at a time, each time
// the jump whose distance then stays closest to a whole number of periods; returns what is
// left of the residual.
long shift_by_periods(Plan& plan, const std::vector<std::size_t>& jumps, long residual,
                      const Partition& input, const PlannerParams& params) {
    // Off a whole number of periods, in frames, for a jump of `distance`.
    const double P = params.period_frames;
    auto phase_error = [P](long distance) {
        const double d = static_cast<double>(distance);
        return std::abs(d - std::round(d / P) * P);
    };
    while (P > 0.0 && residual != 0 && !jumps.empty()) {
        const long step = residual > 0 ? 1 : -1;
        std::size_t best = plan.windows.size();
        double best_change = INFINITY;
        for (std::size_t k : jumps) {
            const OutputWindow& s = plan.windows[k];
            const OutputWindow& prev = plan.windows[k - 1];
            const long limit = std::max(
                1L, static_cast<long>(params.max_residual_share *
                                      static_cast<double>(input.length(window_of(input, s.in_begin)))));
            const long moved = static_cast<long>(input.begin(window_of(input, s.in_begin + s.length - 1))) -
                               static_cast<long>(s.in_begin);
            if (std::abs(moved + step) > limit || (step > 0 && s.in_begin == 0) ||
                (step < 0 && s.length <= 2))
                continue;
            const long distance =
                static_cast<long>(prev.in_begin + prev.length) - static_cast<long>(s.in_begin);
            // The smallest resulting error first: the correction spreads over the jumps
            // instead of piling onto one.
            const double after = phase_error(distance + step);
            if (after < best_change) {
                best_change = after;
                best = k;
            }
        }
        if (best == plan.windows.size()) break;
        OutputWindow& s = plan.windows[best];
        s.in_begin = static_cast<std::size_t>(static_cast<long>(s.in_begin) - step);
        s.length = static_cast<std::size_t>(static_cast<long>(s.length) + step);
        residual -= step;
    }
    return residual;
}

// Spreads the residual evenly over the jumps (cheapest first), each by at most its share;
// returns what is left.
long spread_over_jumps(Plan& plan, const std::vector<std::size_t>& jumps, long residual,
                       const PlannerParams& params) {
    const long per_jump = jumps.empty() ? 0
                                        : (std::abs(residual) + static_cast<long>(jumps.size()) - 1) /
                                              static_cast<long>(jumps.size());
    for (std::size_t k : jumps) {
        if (residual == 0) break;
        OutputWindow& s = plan.windows[k];
        const long limit = static_cast<long>(params.max_residual_share * static_cast<double>(s.length));
        long delta = std::clamp(residual, -std::min(per_jump, limit), std::min(per_jump, limit));
        // Lengthen by starting earlier (never before the input or before the previous
        // window's start), shorten by starting later (keeping a window to fold).
        if (delta > 0) delta = std::min<long>(delta, static_cast<long>(s.in_begin));
        if (delta < 0) delta = -std::min<long>(-delta, static_cast<long>(s.length) - 2);
        s.in_begin = static_cast<std::size_t>(static_cast<long>(s.in_begin) - delta);
        s.length = static_cast<std::size_t>(static_cast<long>(s.length) + delta);
        residual -= delta;
    }
    return residual;
}

// Still off (few or no jumps): add one jump at the cheapest interior bound, or in the
// middle of a one-window input, repeating or skipping exactly what is left.
void split_for_residual(Plan& plan, long residual, const Partition& input,
                        const std::vector<double>& window_cost) {
    while (residual != 0) {
        std::size_t best_k = plan.windows.size() / 2;
        double best_cost = INFINITY;
        for (std::size_t k = 1; k < plan.windows.size(); ++k) {
            const double c = window_cost[window_of(input, plan.windows[k].in_begin)];
            if (c < best_cost) {
                best_cost = c;
                best_k = k;
            }
        }
        // Split output window best_k-1 (or the only window) at a point x in the input.
        std::size_t k = plan.windows.size() == 1 ? 0 : best_k - 1;
        OutputWindow& s = plan.windows[k];
        if (residual > 0) {
            const std::size_t d = std::min<std::size_t>(static_cast<std::size_t>(residual), s.length / 2 + 1);
            const std::size_t x = s.in_begin + s.length - (s.length - d) / 2;  // jump back by d at x
            OutputWindow first{s.in_begin, x - s.in_begin};
            OutputWindow second{x - d, s.in_begin + s.length - (x - d)};
            plan.windows[k] = first;
            plan.windows.insert(plan.windows.begin() + static_cast<long>(k) + 1, second);
            residual -= static_cast<long>(d);
        } else {
            // Drop d frames from the middle of the longest window.
            std::size_t longest = 0;
            for (std::size_t i = 0; i < plan.windows.size(); ++i)
                if (plan.windows[i].length > plan.windows[longest].length) longest = i;
            OutputWindow& w = plan.windows[longest];
            if (w.length < 3) throw Error("the output is too short for the input's windows");
            const std::size_t d = std::min<std::size_t>(static_cast<std::size_t>(-residual), w.length - 2);
            const std::size_t x = w.in_begin + (w.length - d) / 2;
            OutputWindow first{w.in_begin, x - w.in_begin};
            OutputWindow second{x + d, w.in_begin + w.length - (x + d)};
            w = first;
            plan.windows.insert(plan.windows.begin() + static_cast<long>(longest) + 1, second);
            residual += static_cast<long>(d);
        }
    }
}

// Exact length: move the starts of the cheapest jumps, a little each; where that is not
// enough, add a jump.
void correct_length(Plan& plan, std::size_t output_frames, const Partition& input,
                    const std::vector<double>& window_cost, const PlannerParams& params) {
    long residual = static_cast<long>(output_frames) - static_cast<long>(plan.output_frames());
    if (residual != 0) {
        std::vector<std::size_t> jumps;
        for (std::size_t k = 1; k < plan.windows.size(); ++k)
            if (plan.is_jump(k)) jumps.push_back(k);
        std::stable_sort(jumps.begin(), jumps.end(), [&](std::size_t a, std::size_t b) {
            return window_cost[window_of(input, plan.windows[a].in_begin)] <
                   window_cost[window_of(input, plan.windows[b].in_begin)];
        });
        residual = shift_by_periods(plan, jumps, residual, input, params);
        residual = spread_over_jumps(plan, jumps, residual, params);
    }
    split_for_residual(plan, residual, input, window_cost);
}

}  // namespace

// The costliest join of a plan's jumps (join_cost over each jump's fold radius).
double costliest_join(const Plan& plan, const JoinCostModel& join) {
    double worst = 0.0;
    for (std::size_t k = 1; k < plan.windows.size(); ++k) {
        if (!plan.is_jump(k)) continue;
        const OutputWindow& a = plan.windows[k - 1];
        worst = std::max(worst, join.cost(a.in_begin + a.length, plan.windows[k].in_begin,
                                          std::max<std::size_t>(1, plan.radii[k])));
    }
    return worst;
}

// The plan cut by `trim` frames at its ends (half before, the rest after), or an empty plan
// when its edge windows cannot lose that much and keep their folds.
Plan trimmed_plan(Plan plan, std::size_t trim, const Partition& input, const PlannerParams& params) {
    const std::size_t front = trim / 2, back = trim - front;
    if (plan.windows.size() < 2) return {};
    OutputWindow& first = plan.windows.front();
    OutputWindow& last = plan.windows.back();
    if (first.length < front + 4 || last.length < back + 4) return {};
    first.in_begin += front;
    first.length -= front;
    last.length -= back;
    assign_radii(plan, input, params, true);
    return plan;
}

Plan plan_exact(const Partition& input, const std::vector<double>& window_cost, const TimeMap& map,
                double rate, std::size_t output_frames, const PlannerParams& params) {
    const std::size_t J = input.window_count();
    const std::size_t N = input.frames();
    if (J == 0 || N == 0) throw Error("the input is empty");
    if (output_frames == 0) throw Error("the requested output is empty");
    if (window_cost.size() != J) throw Error("one cost per window is needed");
    if (!(rate > 0)) throw Error("the rate must be positive");

    const std::vector<double> mapped = mapped_bounds(input, map, rate, output_frames);
    std::vector<bool> is_protected(J);
    for (std::size_t j = 0; j < J; ++j)
        is_protected[j] = j == 0 || j + 1 == J || !(window_cost[j] < params.protect_cost);
    const std::vector<double> target =
        target_positions(input, window_cost, is_protected, mapped, params.recovery_frames);

    const DiffusionInput diffusion{input, window_cost, is_protected, mapped, target, params};
    Plan plan = ErrorDiffusion(diffusion).run();
    if (params.jump_radius > 0) merge_contiguous(plan);
    correct_length(plan, output_frames, input, window_cost, params);
    if (params.jump_radius > 0) merge_contiguous(plan);
    const bool subsample = params.subsample_joins && params.join_cost && params.jump_radius > 0;
    assign_radii(plan, input, params, !subsample);
    if (subsample) {
        // Windows that start in a noise-like one keep whole samples, and so does the last (it
        // ends the input). Protected windows inside may move with the drift (at most
        // subsample_reach frames, an onset by a millisecond or so).
        align_subsample(plan, params, [&](std::size_t k) {
            const OutputWindow& s = plan.windows[k];
            return window_cost[window_of(input, s.in_begin)] < params.free_shift_cost &&
                   s.in_begin + s.length < N;
        });
    }
    return plan;
}

// With trim_period_frames: where the length asks for a jump off a whole period, the plan of the
// few frames longer output that needs none, cut back at its ends, if its costliest join is
// cheaper.
Plan plan_warp(const Partition& input, const std::vector<double>& window_cost, const TimeMap& map,
               double rate, std::size_t output_frames, const PlannerParams& params) {
    Plan plan = plan_exact(input, window_cost, map, rate, output_frames, params);
    const double P = params.trim_period_frames;
    if (!(P > 0.0) || params.trim_frames == 0 || !params.join_cost || plan.jump_count() == 0) return plan;
    const double difference = static_cast<double>(input.frames()) - static_cast<double>(output_frames);
    const double off = difference - std::floor(difference / P) * P;  // in [0, P)
    const auto trim = static_cast<std::size_t>(std::lround(off));
    // Shared by enough jumps, the difference moves each by a small share of a period.
    const bool few_jumps = off > 0.125 * P * static_cast<double>(plan.jump_count());
    if (trim == 0 || trim > params.trim_frames || !few_jumps) return plan;
    Plan longer = trimmed_plan(plan_exact(input, window_cost, map, rate, output_frames + trim, params), trim,
                               input, params);
    if (longer.windows.empty() || !check_plan(longer).empty() || longer.output_frames() != output_frames)
        return plan;
    return costliest_join(longer, *params.join_cost) < costliest_join(plan, *params.join_cost) ? longer
                                                                                               : plan;
}

}  // namespace warp
