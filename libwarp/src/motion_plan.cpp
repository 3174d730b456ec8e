#include "warp/motion_plan.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "warp/error.hpp"
#include "warp/motion_partition.hpp"
#include "warp/warp.hpp"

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
        moving_spread.empty() ? 1.0 : moving_spread[static_cast<std::size_t>(0.9 * static_cast<double>(moving_spread.size() - 1))];
    std::vector<double> scale(spread.size());
    for (std::size_t c = 0; c < spread.size(); ++c) scale[c] = std::max(spread[c], floor);
    return scale;
}

std::size_t window_radius(std::size_t window, double fraction) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(fraction * static_cast<double>(window))));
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
Cycle group_cycle(const Track& curves, const std::vector<std::size_t>& channels, const CycleParams& params) {
    std::vector<Cycle> members;
    Cycle best_unfound;
    for (std::size_t c : channels) {
        const Cycle m = detect_cycle(curves.channels[c].data(), curves.frames(), curves.rate, params);
        if (m.found) members.push_back(m);
        else if (m.confidence > best_unfound.confidence) best_unfound = m;
    }
    if (members.empty()) return best_unfound;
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

PoseDistance pose_distance(const Track& curves, const std::vector<std::size_t>& channels) {
    const std::vector<double> spread = spreads(curves);
    return PoseDistance(curves, moving(channels, spread), pose_scales(spread));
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
                                    const Partition& p, std::size_t window, const MotionPlanParams& params) {
    PlannerParams planner = params.planner;
    if (planner.join_cost) return planner;
    std::size_t radius = 0;
    for (std::size_t r : p.radii) radius = std::max(radius, r);
    planner.join_cost = std::make_shared<PoseJoinCost>(pose_distance(curves, channels), std::max<std::size_t>(1, radius));
    planner.jump_radius = 0;
    planner.recovery_frames = window;
    planner.free_shift_cost = planner.protect_cost;
    planner.shift_frames =
        static_cast<std::size_t>(std::max(2L, std::lround(params.search_fraction * static_cast<double>(window)) + 1));
    return planner;
}

std::vector<std::size_t> all_channels(const Track& curves, const std::vector<GroupCycle>& groups) {
    std::vector<std::size_t> all;
    for (const GroupCycle& g : groups) all.insert(all.end(), g.group.channels.begin(), g.group.channels.end());
    if (all.empty())
        for (std::size_t c = 0; c < curves.channel_count(); ++c) all.push_back(c);
    return all;
}

}  // namespace

std::vector<GroupCycle> detect_group_cycles(const Track& curves, const std::vector<ChannelGroup>& groups,
                                            const CycleParams& params) {
    std::vector<GroupCycle> out;
    const std::vector<double> spread = spreads(curves);
    for (const ChannelGroup& g : groups) {
        // Constant curves have no cycle and would only add noise to the group's choice.
        out.push_back({g, group_cycle(curves, moving(g.channels, spread), params)});
    }
    return out;
}

std::vector<double> motion_window_costs(const Track& curves, const Partition& p,
                                        const std::vector<std::size_t>& channels, double protect_ratio) {
    const std::size_t J = p.window_count();
    const std::size_t n = curves.frames();
    const std::vector<double> spread = spreads(curves);
    const std::vector<std::size_t> used = moving(channels, spread);
    const std::vector<double> scale = pose_scales(spread);
    std::vector<double> mismatch(J, 0.0);
    for (std::size_t j = 0; j < J; ++j) {
        const long L = static_cast<long>(p.length(j));
        double best = INFINITY;
        for (long side : {-1L, 1L}) {
            double sum = 0.0;
            std::size_t count = 0;
            for (std::size_t t = p.begin(j); t < p.end(j); ++t) {
                const long u = static_cast<long>(t) + side * L;
                if (u < 0 || u >= static_cast<long>(n)) continue;
                for (std::size_t c : used) {
                    const double d = (curves.channels[c][u] - curves.channels[c][t]) / scale[c];
                    sum += d * d;
                }
                ++count;
            }
            // A side that reaches past the clip for more than half the window says nothing.
            if (count * 2 >= p.length(j) && !used.empty()) best = std::min(best, std::sqrt(sum / (count * used.size())));
        }
        mismatch[j] = best;
    }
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

MotionAnalysis analyse_motion(const Track& curves, const std::vector<ChannelGroup>& groups,
                              const MotionPlanParams& params) {
    MotionAnalysis a;
    const std::size_t n = curves.frames();
    if (n < 2) throw Error("the motion is too short to warp (" + std::to_string(n) + " frames)");
    a.groups = detect_group_cycles(curves, groups, params.cycle);
    // A body with legs is periodic when its legs are: a cycle only the spine or one arm shows
    // (a jitter, a sway) is not a gait. Without legs (CSV tracks, one whole-body group), any group.
    bool has_legs = false;
    for (const GroupCycle& gc : a.groups) has_legs = has_legs || gc.group.is_leg;
    for (std::size_t g = 0; g < a.groups.size(); ++g) {
        const GroupCycle& gc = a.groups[g];
        if (!gc.cycle.found || (has_legs && !gc.group.is_leg)) continue;
        if (a.driving_group < 0 || gc.cycle.frames > a.groups[a.driving_group].cycle.frames)
            a.driving_group = static_cast<int>(g);
    }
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
        if (!(a.cycle_frames > 0)) a.cycle_frames = std::max(1.0, std::round(curves.rate));
    }
    a.window = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(a.cycle_frames)), 4, n);
    std::vector<std::size_t> all;
    for (const ChannelGroup& g : groups) all.insert(all.end(), g.channels.begin(), g.channels.end());
    if (all.empty())
        for (std::size_t c = 0; c < curves.channel_count(); ++c) all.push_back(c);
    // Bounds where the pose is most like itself one window later, windows within a few
    // percent of the cycle: each window is one true cycle, so a repeat keeps its phase.
    const PhaseMatchedPartition pm =
        phase_matched_partition(pose_distance(curves, all), std::max(4.0, a.cycle_frames), phase_match_params(a.window, params));
    a.partition = pm.partition;
    a.seam_mismatch = pm.seam_mismatch;
    a.cost = motion_window_costs(curves, a.partition, all, params.protect_ratio);
    // A window whose end does not meet its start (seam much worse than the median one) is not
    // repeated or dropped either.
    std::vector<double> seams;
    for (double m : pm.seam_mismatch)
        if (std::isfinite(m)) seams.push_back(m);
    const double typical = std::max(1e-6, median(seams));
    for (std::size_t j = 0; j < a.cost.size(); ++j) {
        const double ratio = pm.seam_mismatch[j] / typical;
        const double seam_cost =
            std::isfinite(ratio) ? std::clamp((ratio - 1.0) / std::max(1e-6, params.protect_ratio - 1.0), 0.0, 1.0) : 1.0;
        a.cost[j] = std::max(a.cost[j], seam_cost);
    }
    return a;
}

MotionWarp warp_motion(const Track& curves,
                       const MotionAnalysis& analysis, const TimeMap& map, std::size_t output_frames,
                       const MotionPlanParams& params) {
    MotionWarp w;
    const PlannerParams planner = motion_planner_params(curves, all_channels(curves, analysis.groups), analysis.partition,
                                                        analysis.window, params);
    const Plan shared = plan_warp(analysis.partition, analysis.cost, map, curves.rate, output_frames, planner);
    w.curves = apply_plan(curves, shared);
    w.plans.push_back(shared);
    w.partitions.push_back(analysis.partition);
    if (params.phase == GroupPhase::Shared) return w;

    // Independent: each group with its own cycle gets its own partition and plan.
    for (const GroupCycle& gc : analysis.groups) {
        if (gc.group.channels.empty()) continue;
        const double cycle = gc.cycle.found ? gc.cycle.frames : analysis.cycle_frames;
        const std::size_t window = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(cycle)), 4, curves.frames());
        const Partition p = phase_matched_partition(pose_distance(curves, gc.group.channels), std::max(4.0, cycle),
                                                    phase_match_params(window, params))
                                .partition;
        const std::vector<double> cost = motion_window_costs(curves, p, gc.group.channels, params.protect_ratio);
        const Plan plan = plan_warp(p, cost, map, curves.rate, output_frames,
                                    motion_planner_params(curves, gc.group.channels, p, window, params));
        const Track part = apply_plan(select_channels(curves, gc.group.channels), plan);
        for (std::size_t k = 0; k < gc.group.channels.size(); ++k) w.curves.channels[gc.group.channels[k]] = part.channels[k];
        w.plans.push_back(plan);
        w.partitions.push_back(p);
    }
    return w;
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
        const double slope = input_frame(static_cast<double>(u) + 0.5) - input_frame(static_cast<double>(u) - 0.5);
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

MotionLoop loop_motion(const Track& curves, const MotionAnalysis& analysis, std::size_t cycles,
                       const MotionPlanParams& params) {
    const std::size_t n = curves.frames();
    if (cycles == 0) throw Error("a loop needs at least one cycle");
    std::vector<std::size_t> all(curves.channel_count());
    for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
    const PoseDistance distance = pose_distance(curves, all);

    // The wrap is a jump like any repeat: its length is searched around the cycles, as the
    // partition searches each window's, and its place where the pose matches best.
    const double exact = analysis.cycle_frames * static_cast<double>(cycles);
    const long centre = std::lround(exact);
    const long reach = std::max(1L, std::lround(params.search_fraction * analysis.cycle_frames));
    MotionLoop best;
    best.seam_mismatch = INFINITY;
    std::size_t best_total = 0, best_radius = 0;
    for (long total = centre - reach; total <= centre + reach; ++total) {
        if (total < static_cast<long>(4 * cycles)) continue;
        const std::size_t T = static_cast<std::size_t>(total);
        const std::size_t radius = window_radius(T / cycles, params.radius_fraction);
        if (T + 2 * radius > n) continue;
        const std::vector<double> sq = distance.squared_mismatch_at_lag(T, radius);
        for (std::size_t s = radius; s + T + radius <= n; ++s) {
            const double m = std::sqrt(sq[s]);
            // Ties (perfect periodicity) go to the length nearest the exact cycle count.
            const bool nearer = std::abs(static_cast<double>(T) - exact) < std::abs(static_cast<double>(best_total) - exact);
            if (m < best.seam_mismatch - 1e-9 || (m < best.seam_mismatch + 1e-9 && nearer)) {
                best.seam_mismatch = m;
                best.begin = s;
                best_total = T;
                best_radius = radius;
            }
        }
    }
    if (!std::isfinite(best.seam_mismatch))
        throw Error("the input (" + std::to_string(n) + " frames) is too short for " + std::to_string(cycles) +
                    " cycles of " + std::to_string(analysis.window) + " frames and the overlap on both sides");

    // The loop's windows: cycles of nearly equal length.
    std::vector<Segment> loop;
    std::size_t at = best.begin;
    for (std::size_t k = 0; k < cycles; ++k) {
        const std::size_t end = best.begin + (best_total * (k + 1) + cycles / 2) / cycles;
        loop.push_back({at, end - at});
        at = end;
    }
    // Unfold [last, all cycles, first]: the wrap joint then occurs at both ends, folded the same
    // way, so the middle part is exactly periodic.
    Plan& plan = best.plan;
    plan.input_frames = n;
    plan.windows.push_back(loop.back());
    plan.windows.insert(plan.windows.end(), loop.begin(), loop.end());
    plan.windows.push_back(loop.front());
    std::size_t shortest = n;
    for (const Segment& s : loop) shortest = std::min(shortest, s.length);
    const std::size_t r = std::min(best_radius, shortest / 2);
    plan.radii.assign(plan.windows.size() + 1, r);
    plan.radii.front() = plan.radii.back() = 0;
    const std::string problem = check_plan(plan);
    if (!problem.empty()) throw Error("internal error: loop plan: " + problem);
    const Track unfolded = apply_plan(curves, plan);
    const std::size_t first = loop.back().length;
    best.curves = make_track(curves.channel_count(), best_total, curves.rate);
    for (std::size_t c = 0; c < curves.channel_count(); ++c)
        std::copy(unfolded.channels[c].begin() + static_cast<long>(first),
                  unfolded.channels[c].begin() + static_cast<long>(first + best_total), best.curves.channels[c].begin());
    best.window = best_total / cycles;
    best.cycles = cycles;
    return best;
}

}  // namespace warp
