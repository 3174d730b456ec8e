#include "warp/motion_warp.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/warp.hpp"
#include "motion/gait_cycles.hpp"
#include "motion/join_overshoot.hpp"
#include "motion/motion_partition.hpp"
#include "motion/steadiest_run.hpp"
#include "warp/error.hpp"

#include "core/parallel_for.hpp"
#include "core/squared_sum_lanes.hpp"

namespace warp {

namespace {

// Spread (standard deviation) of each channel; 0 for constants. Four channels at a time, each
// summed in frame order as one channel alone would be (same values): one running sum waits on
// the previous addition, four interleaved ones do not.
std::vector<double> spreads(const Track& t) {
    constexpr std::size_t kLanes = 4;
    std::vector<double> s(t.channel_count(), 0.0);
    const std::size_t n = t.frames();
    const double count = static_cast<double>(std::max<std::size_t>(1, n));
    for (std::size_t c0 = 0; c0 < t.channel_count(); c0 += kLanes) {
        const std::size_t lanes = std::min(kLanes, t.channel_count() - c0);
        const float* ch[kLanes];
        for (std::size_t k = 0; k < kLanes; ++k) ch[k] = t.channels[c0 + std::min(k, lanes - 1)].data();
        double mean[kLanes] = {0.0, 0.0, 0.0, 0.0}, sq[kLanes] = {0.0, 0.0, 0.0, 0.0};
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < kLanes; ++k) mean[k] += ch[k][i];
        for (std::size_t k = 0; k < kLanes; ++k) mean[k] /= count;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < kLanes; ++k) sq[k] += (ch[k][i] - mean[k]) * (ch[k][i] - mean[k]);
        for (std::size_t k = 0; k < lanes; ++k) s[c0 + k] = std::sqrt(sq[k] / count);
    }
    return s;
}

// Channels worth comparing: those that move (above a millionth of the largest spread of their kind
// would be too fine; constants are left out).
std::vector<std::size_t> moving(const std::vector<std::size_t>& channels, const std::vector<double>& spread) {
    std::vector<std::size_t> out;
    for (std::size_t c : channels)
        if (spread[c] > 1e-7) out.push_back(c);
    return out;
}

double median(std::vector<double> v);
// What a unit of difference is worth per channel when poses are compared: the channel's own
// spread, but never less than that of the 90th-percentile moving channel. Rotation curves
// (radians) then count by how much the joint swings, so curves that hardly move (a finger, the
// capture jitter of an end joint) weigh little and cannot hide the phase of the legs; the few
// curves in other units (root height and speed in cm) count as one big swing each.
std::vector<double> pose_scales(const std::vector<double>& spread) {
    std::vector<double> moving_spread;
    for (double s : spread)
        if (s > 1e-7) moving_spread.push_back(s);
    std::sort(moving_spread.begin(), moving_spread.end());
    const double floor =
        moving_spread.empty()
            ? 1.0
            : moving_spread[static_cast<std::size_t>(0.9 * static_cast<double>(moving_spread.size() - 1))];
    std::vector<double> scale(spread.size());
    for (std::size_t c = 0; c < spread.size(); ++c) scale[c] = std::max(spread[c], floor);
    return scale;
}

std::size_t window_radius(std::size_t window, double fraction) {
    return std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(fraction * static_cast<double>(window))));
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

Track select_channels(const Track& t, const std::vector<std::size_t>& channels) {
    Track out;
    out.rate = t.rate;
    for (std::size_t c : channels) out.channels.push_back(t.channels[c]);
    return out;
}

// The group's cycle: the largest member cycle (paper), among the members that are nearly as
// sure as the surest one, and not counting a member that locked onto a multiple of another
// member's cycle (a noisy curve's autocorrelation can peak at two strides instead of one).
// A group none of whose members shows a cycle, in a clip too short for the autocorrelation to
// measure one (it needs two cycles; a lab clip of one gait cycle holds about 1.05): the lag where
// the group's pose, all its curves together, comes back to itself (detect_closing_cycle).
// cycles: detect_cycle of each of `channels`, in their order.
Cycle group_cycle(const Track& curves, const std::vector<std::size_t>& channels, const Cycle* cycles,
                  const CycleParams& params, const std::vector<double>& scale) {
    std::vector<Cycle> members;
    Cycle best_unfound;
    for (std::size_t k = 0; k < channels.size(); ++k) {
        const Cycle& m = cycles[k];
        if (m.found)
            members.push_back(m);
        else if (m.confidence > best_unfound.confidence)
            best_unfound = m;
    }
    if (members.empty()) {
        const Cycle closing = detect_closing_cycle(curves, channels, scale, params);
        return closing.found ? closing : best_unfound;
    }
    double surest = 0.0;
    for (const Cycle& m : members) surest = std::max(surest, m.confidence);
    Cycle best;
    for (const Cycle& m : members) {
        if (m.confidence < 0.8 * surest) continue;
        bool multiple = false;
        for (const Cycle& o : members) {
            const double k = std::round(m.frames / o.frames);
            if (k >= 2 && std::abs(m.frames - k * o.frames) < 0.1 * o.frames) multiple = true;
        }
        if (!multiple && (!best.found || m.frames > best.frames)) best = m;
    }
    return best.found ? best : members.front();
}

// spread: spreads(curves), measured once by the caller.
PoseDistance pose_distance(const Track& curves, const std::vector<std::size_t>& channels,
                           const std::vector<double>& spread, unsigned threads = 1) {
    return PoseDistance(curves, moving(channels, spread), pose_scales(spread), threads);
}

// The analysis' spreads when they are those of `curves` (the clip it measured), else measured.
std::vector<double> spreads_of(const Track& curves, const MotionAnalysis& analysis) {
    return analysis.spread.size() == curves.channel_count() ? analysis.spread : spreads(curves);
}

PhaseMatchParams phase_match_params(std::size_t window, const MotionPlanParams& params) {
    PhaseMatchParams p;
    p.radius = window_radius(window, params.radius_fraction);
    p.search_fraction = params.search_fraction;
    return p;
}

// The shared planner, told how motion joins: a jump lands where the pose matches best (the
// landing on the last window moves each jump by a few frames at most, to its best lag), the
// output gets back on the map about one cycle after an edge, and every free window is a cycle
// (none is noise-like, to be cut anywhere).
PlannerParams motion_planner_params(const Track& curves, const std::vector<std::size_t>& channels,
                                    const std::vector<double>& spread, const Partition& p, std::size_t window,
                                    const MotionPlanParams& params, std::size_t continued = 0) {
    PlannerParams planner = params.planner;
    if (planner.join_cost) return planner;
    std::size_t radius = 0;
    for (std::size_t r : p.radii) radius = std::max(radius, r);
    planner.join_cost = std::make_shared<PoseJoinCost>(
        pose_distance(curves, channels, spread, params.threads), std::max<std::size_t>(1, radius), continued,
        curves.frames() - continued);
    planner.jump_radius = 0;
    planner.threads = params.threads;  // PoseJoinCost::costs needs no lock
    planner.recovery_frames = window;
    planner.free_shift_cost = planner.protect_cost;
    planner.shift_frames = static_cast<std::size_t>(
        std::max(2L, std::lround(params.search_fraction * static_cast<double>(window)) + 1));
    // The edge windows are whole input frames, not folded on their outer side: a jump next to
    // one may fold over all of it. A length off whole cycles by up to a third of a cycle may be
    // taken from the ends, a cut without a seam, rather than by landing a jump off its cycle.
    planner.whole_edge_folds = true;
    planner.trim_period_frames = static_cast<double>(window);
    planner.trim_frames = window / 3;
    return planner;
}

std::vector<std::size_t> all_channels(const Track& curves, const std::vector<GroupCycle>& groups) {
    std::vector<std::size_t> all;
    for (const GroupCycle& g : groups)
        all.insert(all.end(), g.group.channels.begin(), g.group.channels.end());
    if (all.empty())
        for (std::size_t c = 0; c < curves.channel_count(); ++c) all.push_back(c);
    return all;
}

// The map of a continued clip: the continuation at each end at rate 1, the clip's map between.
TimeMap continued_map(const TimeMap& map, double rate, std::size_t frames) {
    const double e = static_cast<double>(frames) / rate;
    std::vector<TimePoint> points{{e, e}};
    for (const TimePoint& q : map.points())
        if (q.input_seconds > 0.0) points.push_back({q.input_seconds + e, q.output_seconds + e});
    return TimeMap::from_points(points, map.input_seconds() + 2.0 * e);
}

// A plan on the continued clip in the clip's frames, cut at output_frames: the edge windows
// lose their continuation, windows past output_frames go, the last one kept ends there. Its
// folds at the first and last jumps may read past the clip (it is the plan that was applied to
// the continued clip, not one check_plan would accept on the clip alone).
Plan clip_plan(Plan plan, std::size_t continued, std::size_t n, std::size_t output_frames) {
    plan.input_frames = n;
    for (OutputWindow& s : plan.windows) s.in_begin = s.in_begin >= continued ? s.in_begin - continued : 0;
    if (plan.windows.empty()) return plan;
    plan.windows.front().length -= continued;
    plan.windows.back().length -= continued;
    std::size_t at = 0, k = 0;
    while (k < plan.windows.size() && at + plan.windows[k].length < output_frames)
        at += plan.windows[k++].length;
    if (k < plan.windows.size()) {
        plan.windows[k].length = output_frames - at;
        plan.windows.resize(k + 1);
        plan.radii.resize(k + 2);
        plan.radii.back() = 0;
    }
    return plan;
}

Track middle_frames(const Track& t, std::size_t skip, std::size_t frames) {
    Track out = make_track(t.channel_count(), frames, t.rate);
    for (std::size_t c = 0; c < t.channel_count(); ++c)
        std::copy(t.channels[c].begin() + static_cast<long>(skip),
                  t.channels[c].begin() + static_cast<long>(skip + frames), out.channels[c].begin());
    return out;
}

}  // namespace

Track continue_by_cycle(const Track& curves, std::size_t period, std::size_t frames,
                        const std::vector<bool>& is_rate) {
    const std::size_t n = curves.frames();
    if (period >= n || frames > period)
        throw Error("internal error: a continuation needs frames <= period < clip");
    Track out = make_track(curves.channel_count(), n + 2 * frames, curves.rate);
    // A cycle that does not close differs in slope as well as in value: the copy that continues
    // the clip would turn at the clip's end as sharply as that difference, and a fold over two
    // such copies keeps the kink. The slope the clip ends with (over the frames it holds past the
    // cycle) eases into the copy's over `ease` frames instead.
    const std::size_t h = std::max<std::size_t>(1, std::min(n - 1 - period, period / 16));
    const double ease = std::max(1.0, static_cast<double>(frames) / 4.0);
    for (std::size_t c = 0; c < curves.channel_count(); ++c) {
        const std::vector<float>& x = curves.channels[c];
        std::vector<float>& y = out.channels[c];
        std::copy(x.begin(), x.end(), y.begin() + static_cast<long>(frames));
        const bool rate = c < is_rate.size() && is_rate[c];
        const double end_offset = rate ? 0.0 : static_cast<double>(x[n - 1]) - x[n - 1 - period];
        const double start_offset = rate ? 0.0 : static_cast<double>(x[period]) - x[0];
        const auto slope = [&](std::size_t a) {
            return (static_cast<double>(x[a + h]) - x[a]) / static_cast<double>(h);
        };
        const double end_slip = rate || period + h >= n ? 0.0 : slope(n - 1 - h) - slope(n - 1 - h - period);
        const double start_slip = rate || period + h >= n ? 0.0 : slope(0) - slope(period);
        for (std::size_t t = 0; t < frames; ++t) {
            const double eased = ease * (1.0 - std::exp(-static_cast<double>(t + 1) / ease));
            y[frames + n + t] = static_cast<float>(x[n + t - period] + end_offset + end_slip * eased);
            y[frames - 1 - t] = static_cast<float>(x[period - 1 - t] - start_offset - start_slip * eased);
        }
    }
    return out;
}

namespace {

// Every curve's own cycle is measured on `threads` threads (each curve alone, so the same
// cycles for any count); the groups then choose among theirs in order.
std::vector<GroupCycle> group_cycles(const Track& curves, const std::vector<ChannelGroup>& groups,
                                     const CycleParams& params, const std::vector<double>& spread,
                                     unsigned threads) {
    // Constant curves have no cycle and would only add noise to the group's choice.
    std::vector<std::vector<std::size_t>> members;
    std::vector<std::size_t> all, first;
    for (const ChannelGroup& g : groups) {
        members.push_back(moving(g.channels, spread));
        first.push_back(all.size());
        all.insert(all.end(), members.back().begin(), members.back().end());
    }
    std::vector<Cycle> cycles(all.size());
    parallel_for(all.size(), threads, [&](std::size_t k, std::size_t) {
        cycles[k] = detect_cycle(curves.channels[all[k]].data(), curves.frames(), curves.rate, params);
    });
    std::vector<GroupCycle> out;
    const std::vector<double> scale = pose_scales(spread);
    for (std::size_t g = 0; g < groups.size(); ++g)
        out.push_back({groups[g], group_cycle(curves, members[g], cycles.data() + first[g], params, scale)});
    return out;
}

// Eight window sides at a time (squared_sum_lanes.hpp: the same values as one by one).
constexpr std::size_t kLanes = SquaredSumLanes::kLanes;

// The RMS difference of window j's frames [b, b + L) from those `side` windows (L frames) away,
// spread-scaled (sum frame by frame, each frame's channels in order); infinity when the side
// reaches past the clip for more than half the window.
double window_side_mismatch(const Track& curves, std::size_t b, std::size_t L, long side,
                            const std::vector<std::size_t>& used, const std::vector<double>& scale) {
    const std::size_t n = curves.frames();
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t t = b; t < b + L; ++t) {
        const long u = static_cast<long>(t) + side * static_cast<long>(L);
        if (u < 0 || u >= static_cast<long>(n)) continue;
        for (std::size_t c : used) {
            const double d = (curves.channels[c][u] - curves.channels[c][t]) / scale[c];
            sum += d * d;
        }
        ++count;
    }
    // A side that reaches past the clip for more than half the window says nothing.
    if (count * 2 >= L && !used.empty()) return std::sqrt(sum / (count * used.size()));
    return INFINITY;
}

// Per window: the better of its two sides (window_side_mismatch). Sides that lie wholly inside
// the clip go eight at a time, sides of one length together (the lanes step through their
// frames in step), the batches on up to `threads` threads; the rest one by one. The same values
// as one by one.
std::vector<double> window_mismatches(const Track& curves, const Partition& p,
                                      const std::vector<std::size_t>& used, const std::vector<double>& scale,
                                      unsigned threads) {
    const std::size_t J = p.window_count();
    const std::size_t n = curves.frames();
    std::vector<double> mismatch(J, INFINITY);
    struct Side {
        std::size_t length, window, begin, other;  // frames [begin, begin + length) against [other, ...)
    };
    std::vector<Side> whole;
    for (std::size_t j = 0; j < J; ++j) {
        const std::size_t b = p.begin(j), L = p.length(j);
        for (long side : {-1L, 1L}) {
            const bool inside = side < 0 ? b >= L : b + 2 * L <= n;
            if (inside && !used.empty() && L > 0)
                whole.push_back({L, j, b, side < 0 ? b - L : b + L});
            else
                mismatch[j] = std::min(mismatch[j], window_side_mismatch(curves, b, L, side, used, scale));
        }
    }
    std::stable_sort(whole.begin(), whole.end(),
                     [](const Side& x, const Side& y) { return x.length < y.length; });
    std::vector<const float*> x(used.size());
    for (std::size_t k = 0; k < used.size(); ++k) x[k] = curves.channels[used[k]].data();
    // The batches first (up to eight sides of one length), then each batch's sides measured on
    // the threads into their own slots; each window then takes the better of its sides.
    std::vector<std::size_t> batch_first;
    for (std::size_t first = 0; first < whole.size();) {
        std::size_t last = first;
        while (last < whole.size() && last - first < kLanes && whole[last].length == whole[first].length)
            ++last;
        batch_first.push_back(first);
        first = last;
    }
    batch_first.push_back(whole.size());
    std::vector<double> side_mismatch(whole.size());
    parallel_for(batch_first.size() - 1, threads, [&](std::size_t batch, std::size_t) {
        const std::size_t first = batch_first[batch], last = batch_first[batch + 1];
        const std::size_t L = whole[first].length;
        // A short batch repeats its last side in the spare lanes.
        std::size_t at[kLanes], other[kLanes];
        for (std::size_t l = 0; l < kLanes; ++l) {
            const Side& sd = whole[std::min(first + l, last - 1)];
            at[l] = sd.begin;
            other[l] = sd.other;
        }
        SquaredSumLanes sums;
        for (std::size_t i = 0; i < L; ++i)
            for (std::size_t k = 0; k < used.size(); ++k) {
                const float* xi = x[k] + i;
                const double sc = scale[used[k]];
                // The difference in float, as window_side_mismatch takes it, then scaled in double.
                const Double2 d0 = Double2{xi[other[0]] - xi[at[0]], xi[other[1]] - xi[at[1]]} / sc;
                const Double2 d1 = Double2{xi[other[2]] - xi[at[2]], xi[other[3]] - xi[at[3]]} / sc;
                const Double2 d2 = Double2{xi[other[4]] - xi[at[4]], xi[other[5]] - xi[at[5]]} / sc;
                const Double2 d3 = Double2{xi[other[6]] - xi[at[6]], xi[other[7]] - xi[at[7]]} / sc;
                sums.add(d0, d1, d2, d3);
            }
        for (std::size_t l = 0; l < last - first; ++l)
            side_mismatch[first + l] = std::sqrt(sums.lane(l) / static_cast<double>(L * used.size()));
    });
    for (std::size_t i = 0; i < whole.size(); ++i) {
        double& best = mismatch[whole[i].window];
        best = std::min(best, side_mismatch[i]);
    }
    return mismatch;
}

std::vector<double> window_costs(const Track& curves, const Partition& p,
                                 const std::vector<std::size_t>& channels, double protect_ratio,
                                 const std::vector<double>& spread, unsigned threads = 1) {
    const std::size_t J = p.window_count();
    const std::vector<double> mismatch =
        window_mismatches(curves, p, moving(channels, spread), pose_scales(spread), threads);
    std::vector<double> interior;
    for (std::size_t j = 1; j + 1 < J; ++j)
        if (std::isfinite(mismatch[j])) interior.push_back(mismatch[j]);
    const double med = std::max(1e-3, median(interior));
    std::vector<double> cost(J, 0.0);
    for (std::size_t j = 0; j < J; ++j) {
        if (!std::isfinite(mismatch[j])) {
            cost[j] = 1.0;
            continue;
        }
        const double ratio = mismatch[j] / med;
        cost[j] = std::clamp((ratio - 1.0) / std::max(1e-6, protect_ratio - 1.0), 0.0, 1.0);
    }
    return cost;
}

}  // namespace

std::vector<GroupCycle> detect_group_cycles(const Track& curves, const std::vector<ChannelGroup>& groups,
                                            const CycleParams& params) {
    return group_cycles(curves, groups, params, spreads(curves), 1);
}

std::vector<double> motion_window_costs(const Track& curves, const Partition& p,
                                        const std::vector<std::size_t>& channels, double protect_ratio) {
    return window_costs(curves, p, channels, protect_ratio, spreads(curves));
}

namespace {

// The driving group: a body with legs is periodic when its legs are (a cycle only the spine or
// one arm shows, a jitter or a sway, is not a gait); without legs (CSV tracks, one whole-body
// group), any group. Of the candidates the longest cycle, so that one locked onto a harmonic
// does not set the window; of those that agree with it (the two legs of one gait), the most
// confident. Sets driving_group and driving_reason.
void choose_driving_group(MotionAnalysis& a) {
    // Two legs of one gait measure the same cycle to well within this; the closing lags of a clip
    // of one cycle differ by more, and its longer one is the cycle.
    constexpr double kAgree = 0.02;
    bool has_legs = false;
    for (const GroupCycle& gc : a.groups) has_legs = has_legs || gc.group.is_leg;
    const auto candidate = [&](const GroupCycle& gc) {
        return gc.cycle.found && (!has_legs || gc.group.is_leg);
    };
    double longest = 0.0;
    std::size_t candidates = 0, agreeing = 0;
    for (const GroupCycle& gc : a.groups)
        if (candidate(gc)) longest = std::max(longest, gc.cycle.frames), ++candidates;
    for (std::size_t g = 0; g < a.groups.size(); ++g) {
        const GroupCycle& gc = a.groups[g];
        if (!candidate(gc) || gc.cycle.frames < (1.0 - kAgree) * longest) continue;
        ++agreeing;
        if (a.driving_group < 0 || gc.cycle.confidence > a.groups[a.driving_group].cycle.confidence)
            a.driving_group = static_cast<int>(g);
    }
    const std::string kind = has_legs ? "leg" : "group";
    if (a.driving_group < 0)
        a.driving_reason.clear();
    else if (candidates == 1)
        a.driving_reason = "the only " + kind + " with a cycle";
    else if (agreeing == candidates)
        a.driving_reason = "the most confident " + kind + "; the " + kind + "s' cycles agree within 2 %";
    else
        a.driving_reason = "the most confident of the " + kind + " cycles within 2 % of the longest";
}

// The driving group and its cycle. Sets driving_group, cycle_found and cycle_frames.
void choose_driving_cycle(MotionAnalysis& a, const MotionPlanParams& params, double rate) {
    choose_driving_group(a);
    a.cycle_found = a.driving_group >= 0;
    if (params.fixed_window > 0) {
        a.cycle_frames = static_cast<double>(params.fixed_window);
    } else if (a.cycle_found) {
        a.cycle_frames = a.groups[a.driving_group].cycle.frames;
    } else {
        // No clear cycle: the most confident candidate lag, else one second.
        double best_confidence = -INFINITY;
        for (const GroupCycle& gc : a.groups)
            if (gc.cycle.frames > 0 && gc.cycle.confidence > best_confidence) {
                best_confidence = gc.cycle.confidence;
                a.cycle_frames = gc.cycle.frames;
            }
        if (!(a.cycle_frames > 0)) a.cycle_frames = std::max(1.0, std::round(rate));
    }
}

// The windows of a partition of the continued clip (`continued` frames before the clip) on the
// clip of n frames itself, their radii clipped to the clip.
Partition clip_partition(const Partition& on_continued, std::size_t continued, std::size_t n) {
    std::vector<std::size_t> bounds{0};
    for (std::size_t j = 1; j + 1 < on_continued.bounds.size(); ++j)
        bounds.push_back(on_continued.bounds[j] - continued);
    bounds.push_back(n);
    Partition p = make_partition_from_bounds(bounds, 0);
    for (std::size_t j = 1; j + 1 < p.bounds.size(); ++j) {
        const std::size_t left = j == 1 ? p.length(0) : p.length(j - 1) / 2;
        const std::size_t right = j + 2 == p.bounds.size() ? p.length(j) : p.length(j) / 2;
        p.radii[j] = std::min({on_continued.radii[j], left, right});
    }
    return p;
}

// A window whose end does not meet its start (seam much worse than the median one) is not
// repeated or dropped either.
void protect_bad_seams(std::vector<double>& cost, const std::vector<double>& seam_mismatch,
                       double protect_ratio) {
    std::vector<double> seams;
    for (double m : seam_mismatch)
        if (std::isfinite(m)) seams.push_back(m);
    const double typical = std::max(1e-6, median(seams));
    for (std::size_t j = 0; j < cost.size(); ++j) {
        const double ratio = seam_mismatch[j] / typical;
        const double seam_cost =
            std::isfinite(ratio) ? std::clamp((ratio - 1.0) / std::max(1e-6, protect_ratio - 1.0), 0.0, 1.0)
                                 : 1.0;
        cost[j] = std::max(cost[j], seam_cost);
    }
}

// A window that turns (more than kTurning) is never repeated or dropped while some interior
// window the planner may repeat walks straight (less than kStraight): repeats of a turning
// window walk a curve, so a walk that goes out, turns and comes back travels less per cycle
// when its turn is repeated (the kept turn takes the extra heading out, not the curved path),
// and it has straight cycles to repeat instead. A clip whose every cycle turns (a walk around a
// corner, or one whose turn spans every cycle) is left as it is. kStraight leaves room for the
// heading a straight walk's window moves with the hips' sway.
void protect_turning_windows(std::vector<double>& cost, const Partition& p, const Track& curves, long turn) {
    constexpr double kTurning = 45.0 * 3.14159265358979323846 / 180.0;
    constexpr double kStraight = 20.0 * 3.14159265358979323846 / 180.0;
    const std::size_t J = p.window_count();
    if (turn < 0 || static_cast<std::size_t>(turn) >= curves.channel_count() || J < 3 || cost.size() != J)
        return;
    const std::vector<float>& rate = curves.channels[static_cast<std::size_t>(turn)];
    std::vector<double> turned(J, 0.0);
    bool straight = false;
    for (std::size_t j = 1; j + 1 < J; ++j) {
        for (std::size_t t = p.begin(j); t < p.end(j) && t < rate.size(); ++t) turned[j] += rate[t];
        turned[j] = std::abs(turned[j]);
        straight = straight || (turned[j] < kStraight && cost[j] < 1.0);
    }
    if (!straight) return;
    for (std::size_t j = 1; j + 1 < J; ++j)
        if (turned[j] > kTurning) cost[j] = 1.0;
}

}  // namespace

MotionAnalysis analyse_motion(const Track& curves, const std::vector<ChannelGroup>& groups,
                              const MotionPlanParams& params) {
    MotionAnalysis a;
    const std::size_t n = curves.frames();
    if (n < 2) throw Error("the motion is too short to warp (" + std::to_string(n) + " frames)");
    // Measured once: the cycles, the partition and the costs all scale poses by it.
    const std::vector<double> spread = spreads(curves);
    a.groups = group_cycles(curves, groups, params.cycle, spread, params.threads);
    choose_driving_cycle(a, params, curves.rate);
    if (a.cycle_found && a.groups[a.driving_group].group.is_leg) {
        // Curves count in a group's support as they count in a pose: by their swing, scaled.
        const std::vector<double> scale = pose_scales(spread);
        std::vector<double> weight(spread.size());
        for (std::size_t c = 0; c < spread.size(); ++c)
            weight[c] = spread[c] > 1e-7 ? (spread[c] / scale[c]) * (spread[c] / scale[c]) : 0.0;
        relate_to_gait(a.groups, a.groups[a.driving_group].cycle.frames, curves, weight);
    }
    a.window = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(a.cycle_frames)), 4, n);
    std::vector<std::size_t> all;
    for (const ChannelGroup& g : groups) all.insert(all.end(), g.channels.begin(), g.channels.end());
    if (all.empty())
        for (std::size_t c = 0; c < curves.channel_count(); ++c) all.push_back(c);
    // Bounds where the pose is most like itself one window later, windows within a few
    // percent of the cycle: each window is one true cycle, so a repeat keeps its phase.
    PhaseMatchParams pmp = phase_match_params(a.window, params);
    const double c = std::max(4.0, a.cycle_frames);
    const long nominal = std::lround(c);
    const std::size_t lmin = static_cast<std::size_t>(
        std::max(4L, nominal - std::max(1L, std::lround(params.search_fraction * c))));
    // A clip too short for one cycle and full folds on both sides (it holds a few frames past
    // its cycle): continued at both ends by its cycle, for the folds.
    const std::size_t period = static_cast<std::size_t>(nominal);
    Track continued;
    std::vector<double> continued_spread;
    if (a.cycle_found && params.fixed_window == 0 && n < lmin + 2 * pmp.radius && period + 3 <= n &&
        pmp.radius <= period) {
        continued = continue_by_cycle(curves, period, pmp.radius, params.rate_curves);
        continued_spread = spreads(continued);
        pmp.continued = pmp.radius;
    }
    PhaseMatchedPartition pm = phase_matched_partition(
        pmp.continued > 0 ? pose_distance(continued, all, continued_spread, params.threads)
                          : pose_distance(curves, all, spread, params.threads),
        c, pmp);
    if (pmp.continued > 0 && pm.partition.window_count() < 3) {  // no whole cycle even so
        pmp.continued = 0;
        pm = phase_matched_partition(pose_distance(curves, all, spread, params.threads), c, pmp);
    }
    const Track& measured = pmp.continued > 0 ? continued : curves;
    a.spread = pmp.continued > 0 ? continued_spread : spread;
    a.seam_mismatch = pm.seam_mismatch;
    a.cost = window_costs(measured, pm.partition, all, params.protect_ratio, a.spread, params.threads);
    if (pmp.continued > 0) {
        a.continued = pmp.continued;
        a.continued_period = period;
        a.continued_partition = pm.partition;
        a.partition = clip_partition(pm.partition, a.continued, n);
    } else {
        a.partition = pm.partition;
    }
    protect_bad_seams(a.cost, pm.seam_mismatch, params.protect_ratio);
    if (a.cycle_found && pmp.continued == 0)
        protect_turning_windows(a.cost, a.partition, curves, params.turn_curve);
    return a;
}

namespace {

// release: when not null (it is `curves` itself), the shared plan's output is made emptying the
// channels `kept` does not keep; only a Shared, not continued, warp reads nothing after that.
// apply_plan (smooth bell) with every join kept within the range the input shows there
// (motion/join_overshoot.hpp).
Track apply_plan_within_range(const Track& input, const Plan& plan, unsigned threads) {
    const std::vector<JoinCorrection> corrections =
        join_overshoot_corrections(input, plan, BellShape::Smooth, threads);
    Track out = apply_plan(input, plan, BellShape::Smooth, threads);
    apply_join_corrections(out, corrections);
    return out;
}

MotionWarp warp_motion_into(const Track& curves, const MotionAnalysis& analysis, const TimeMap& map,
                            std::size_t output_frames, const MotionPlanParams& params, Track* release,
                            const KeptChannels* kept) {
    MotionWarp w;
    if (output_frames < analysis.window && output_frames < curves.frames()) {
        // Shorter than one cycle: no whole cycle can be dropped, so the steadiest run of frames.
        const Plan run = steadiest_run_plan(pose_distance(curves, all_channels(curves, analysis.groups),
                                                          spreads_of(curves, analysis), params.threads),
                                            analysis.window, output_frames);
        w.curves = release ? apply_plan(*release, run, BellShape::Smooth, params.threads, *kept)
                           : apply_plan(curves, run, BellShape::Smooth, params.threads);
        w.plans.push_back(run);
        w.partitions.push_back(analysis.partition);
        return w;
    }
    if (analysis.continued > 0) {
        // The plan of the continued clip; its edge windows hold the continuation, cut off again.
        const std::size_t e = analysis.continued;
        const Track continued = continue_by_cycle(curves, analysis.continued_period, e, params.rate_curves);
        const PlannerParams planner = motion_planner_params(
            continued, all_channels(curves, analysis.groups), spreads_of(continued, analysis),
            analysis.continued_partition, analysis.window, params, e);
        // One whole cycle between two short edges: the output is the edges and whole copies of
        // the cycle, at least output_frames of them, cut at output_frames (it ends in the last
        // copy). Landing the exact length instead would move every jump off the cycle by a share
        // of what is left, up to half a cycle.
        const Partition& cp = analysis.continued_partition;
        std::size_t planned = output_frames;
        if (cp.window_count() == 3) {
            const std::size_t cycle = cp.length(1), edges = curves.frames() - cycle;
            const std::size_t copies =
                output_frames > edges ? (output_frames - edges + cycle - 1) / cycle : 1;
            planned = edges + std::max<std::size_t>(1, copies) * cycle;
        }
        const Plan plan = plan_warp(cp, analysis.cost, continued_map(map, curves.rate, e), curves.rate,
                                    planned + 2 * e, planner);
        w.curves = middle_frames(apply_plan_within_range(continued, plan, params.threads), e, output_frames);
        w.plans.push_back(clip_plan(plan, e, curves.frames(), output_frames));
        w.partitions.push_back(analysis.partition);
        return w;  // one shared plan (groups planned apart need the whole-cycle room this clip lacks)
    }
    const std::vector<double> spread = spreads_of(curves, analysis);
    // The planner's pose distance (a scaled copy of the curves) is gone before the output is made, which then
    // reuses its memory instead of fresh pages the kernel must zero.
    const Plan shared = [&] {
        const PlannerParams planner =
            motion_planner_params(curves, all_channels(curves, analysis.groups), spread, analysis.partition,
                                  analysis.window, params);
        return plan_warp(analysis.partition, analysis.cost, map, curves.rate, output_frames, planner);
    }();
    const std::vector<JoinCorrection> within_range =
        join_overshoot_corrections(curves, shared, BellShape::Smooth, params.threads);
    w.curves = release ? apply_plan(*release, shared, BellShape::Smooth, params.threads, *kept)
                       : apply_plan(curves, shared, BellShape::Smooth, params.threads);
    apply_join_corrections(w.curves, within_range);
    w.plans.push_back(shared);
    w.partitions.push_back(analysis.partition);
    if (params.phase == GroupPhase::Shared) return w;

    // Independent: each group with its own cycle gets its own partition and plan.
    for (const GroupCycle& gc : analysis.groups) {
        if (gc.group.channels.empty()) continue;
        const double cycle = gc.cycle.found ? gc.cycle.frames : analysis.cycle_frames;
        const std::size_t window =
            std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(cycle)), 4, curves.frames());
        const Partition p = phase_matched_partition(pose_distance(curves, gc.group.channels, spread),
                                                    std::max(4.0, cycle), phase_match_params(window, params))
                                .partition;
        const std::vector<double> cost =
            window_costs(curves, p, gc.group.channels, params.protect_ratio, spread);
        const Plan plan =
            plan_warp(p, cost, map, curves.rate, output_frames,
                      motion_planner_params(curves, gc.group.channels, spread, p, window, params));
        const Track part = apply_plan_within_range(select_channels(curves, gc.group.channels), plan, 1);
        for (std::size_t k = 0; k < gc.group.channels.size(); ++k)
            w.curves.channels[gc.group.channels[k]] = part.channels[k];
        w.plans.push_back(plan);
        w.partitions.push_back(p);
    }
    return w;
}

}  // namespace

MotionWarp warp_motion(const Track& curves, const MotionAnalysis& analysis, const TimeMap& map,
                       std::size_t output_frames, const MotionPlanParams& params) {
    return warp_motion_into(curves, analysis, map, output_frames, params, nullptr, nullptr);
}

MotionWarp warp_motion(Track& curves, const KeptChannels& kept, const MotionAnalysis& analysis,
                       const TimeMap& map, std::size_t output_frames, const MotionPlanParams& params) {
    const bool releases = analysis.continued == 0 && params.phase == GroupPhase::Shared;
    return warp_motion_into(curves, analysis, map, output_frames, params, releases ? &curves : nullptr,
                            &kept);
}

Track resample_motion(const Track& curves, const TimeMap& map, std::size_t output_frames,
                      const std::vector<bool>& is_rate) {
    const std::size_t n = curves.frames();
    Track out = make_track(curves.channel_count(), output_frames, curves.rate);
    if (n == 0 || output_frames == 0) return out;
    const double out_seconds = map.output_seconds();
    const double in_frames_per_second = curves.rate;
    auto input_frame = [&](double u) {
        const double s = u / static_cast<double>(output_frames) * out_seconds;
        return std::clamp(map.input_of_output(s) * in_frames_per_second, 0.0, static_cast<double>(n - 1));
    };
    for (std::size_t u = 0; u < output_frames; ++u) {
        const double x = input_frame(static_cast<double>(u));
        const double slope =
            input_frame(static_cast<double>(u) + 0.5) - input_frame(static_cast<double>(u) - 0.5);
        const auto i = static_cast<std::size_t>(std::floor(x));
        const std::size_t i1 = std::min(i + 1, n - 1);
        const double f = x - static_cast<double>(i);
        for (std::size_t c = 0; c < curves.channel_count(); ++c) {
            double v = (1.0 - f) * curves.channels[c][i] + f * curves.channels[c][i1];
            if (c < is_rate.size() && is_rate[c]) v *= std::max(0.0, slope);
            out.channels[c][u] = static_cast<float>(v);
        }
    }
    return out;
}

namespace {

// What the search for a loop's wrap reads: the pose distance on the (continued) clip of m
// frames, whose clip proper is n frames from frame e.
struct WrapSearch {
    const PoseDistance& distance;
    std::size_t n = 0, m = 0, e = 0;
    double radius_fraction = 0.5;
    long reach = 1;  // lengths within this many frames of the cycles are tried

    // A total length of `distinct` cycles that fits, and its fold radius.
    bool usable(long total, std::size_t distinct, std::size_t& radius) const {
        if (total < static_cast<long>(4 * distinct)) return false;
        const std::size_t T = static_cast<std::size_t>(total);
        radius = window_radius(T / distinct, radius_fraction);
        return T + 2 * radius <= m && T <= n;
    }
    std::vector<std::vector<double>> mismatches(long centre, std::size_t distinct) const;
};

// The squared wrap mismatches of every length tried (index total - (centre - reach)), those of
// one radius in one pass.
std::vector<std::vector<double>> WrapSearch::mismatches(long centre, std::size_t distinct) const {
    std::vector<std::vector<double>> at_length(static_cast<std::size_t>(2 * reach + 1));
    for (long total = centre - reach; total <= centre + reach;) {
        std::size_t radius = 0, next_radius = 0;
        if (!usable(total, distinct, radius)) {
            ++total;
            continue;
        }
        long last = total;
        while (last < centre + reach && usable(last + 1, distinct, next_radius) && next_radius == radius)
            ++last;
        std::vector<std::vector<double>> run = distance.squared_mismatch_at_lags(
            static_cast<std::size_t>(total), static_cast<std::size_t>(last - total + 1), radius);
        for (long k = total; k <= last; ++k)
            at_length[static_cast<std::size_t>(k - (centre - reach))] = std::move(run[k - total]);
        total = last + 1;
    }
    return at_length;
}

// The best wrap found: where the looped cycles start, how many distinct ones, their total length
// and fold radius.
struct WrapChoice {
    double mismatch = INFINITY;
    std::size_t begin = 0, distinct = 0, total = 0, radius = 0;
};

// The wrap is a jump like any repeat: its length is searched around the cycles, as the
// partition searches each window's, and its place where the pose matches best. A clip that
// cannot hold the cycles gives its best single cycle, repeated.
WrapChoice best_wrap(const WrapSearch& w, double cycle_frames, std::size_t cycles) {
    WrapChoice best;
    for (const std::size_t distinct : {cycles, std::size_t{1}}) {
        const double exact = cycle_frames * static_cast<double>(distinct);
        const long centre = std::lround(exact);
        const std::vector<std::vector<double>> at_length = w.mismatches(centre, distinct);
        for (long total = centre - w.reach; total <= centre + w.reach; ++total) {
            std::size_t radius = 0;
            if (!w.usable(total, distinct, radius)) continue;
            const std::size_t T = static_cast<std::size_t>(total);
            const std::vector<double>& sq = at_length[static_cast<std::size_t>(total - (centre - w.reach))];
            for (std::size_t s = std::max(radius, w.e); s + T + radius <= w.m && s + T <= w.e + w.n; ++s) {
                const double mm = std::sqrt(sq[s]);
                // Ties (perfect periodicity) go to the length nearest the exact cycle count.
                const bool nearer = std::abs(static_cast<double>(T) - exact) <
                                    std::abs(static_cast<double>(best.total) - exact);
                if (mm < best.mismatch - 1e-9 || (mm < best.mismatch + 1e-9 && nearer))
                    best = {mm, s, distinct, T, radius};
            }
        }
        if (std::isfinite(best.mismatch) || distinct == 1) break;
    }
    return best;
}

// The loop's windows: its distinct cycles, of nearly equal length, `cycles` of them in turn.
std::vector<OutputWindow> loop_windows(const WrapChoice& best, std::size_t cycles) {
    const std::size_t d = best.distinct;
    std::vector<OutputWindow> distinct_windows;
    std::size_t at = best.begin;
    for (std::size_t k = 0; k < d; ++k) {
        const std::size_t end = best.begin + (best.total * (k + 1) + d / 2) / d;
        distinct_windows.push_back({at, end - at});
        at = end;
    }
    std::vector<OutputWindow> loop;
    for (std::size_t k = 0; k < cycles; ++k) loop.push_back(distinct_windows[k % d]);
    return loop;
}

// Unfold [last, all cycles, first]: the wrap joint then occurs at both ends, folded the same
// way, so the middle part is exactly periodic.
Plan unfolded_loop_plan(const std::vector<OutputWindow>& loop, std::size_t input_frames, std::size_t radius) {
    Plan plan;
    plan.input_frames = input_frames;
    plan.windows.push_back(loop.back());
    plan.windows.insert(plan.windows.end(), loop.begin(), loop.end());
    plan.windows.push_back(loop.front());
    std::size_t shortest = input_frames;
    for (const OutputWindow& sgm : loop) shortest = std::min(shortest, sgm.length);
    const std::size_t r = std::min(radius, shortest / 2);
    plan.radii.assign(plan.windows.size() + 1, r);
    plan.radii.front() = plan.radii.back() = 0;
    const std::string problem = check_plan(plan);
    if (!problem.empty()) throw Error("internal error: loop plan: " + problem);
    return plan;
}

}  // namespace

MotionLoop loop_motion(const Track& curves, const MotionAnalysis& analysis, std::size_t cycles,
                       const MotionPlanParams& params) {
    const std::size_t n = curves.frames();
    if (cycles == 0) throw Error("a loop needs at least one cycle");
    // A continued clip: the loop's frames are the clip's, its folds may read the continuation.
    const std::size_t e = analysis.continued;
    const Track continued =
        e > 0 ? continue_by_cycle(curves, analysis.continued_period, e, params.rate_curves) : Track{};
    const Track& source = e > 0 ? continued : curves;
    const std::size_t m = source.frames();
    std::vector<std::size_t> all(curves.channel_count());
    for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
    const PoseDistance distance = pose_distance(source, all, spreads_of(source, analysis));
    const long reach = std::max(1L, std::lround(params.search_fraction * analysis.cycle_frames));
    const WrapChoice wrap =
        best_wrap({distance, n, m, e, params.radius_fraction, reach}, analysis.cycle_frames, cycles);
    if (!std::isfinite(wrap.mismatch))
        throw Error("the input (" + std::to_string(n) + " frames) is too short for one cycle of " +
                    std::to_string(analysis.window) + " frames and the overlap on both sides");

    MotionLoop best;
    best.seam_mismatch = wrap.mismatch;
    best.begin = wrap.begin;
    best.distinct = wrap.distinct;
    const std::vector<OutputWindow> loop = loop_windows(wrap, cycles);
    std::size_t loop_frames = 0;
    for (const OutputWindow& sgm : loop) loop_frames += sgm.length;
    best.plan = unfolded_loop_plan(loop, m, wrap.radius);
    best.curves = middle_frames(apply_plan_within_range(source, best.plan, params.threads),
                                loop.back().length, loop_frames);
    best.begin -= e;
    best.window = loop_frames / cycles;
    best.cycles = cycles;
    if (e > 0) {
        best.plan.input_frames = n;
        for (OutputWindow& sgm : best.plan.windows) sgm.in_begin -= e;
    }
    return best;
}

}  // namespace warp
