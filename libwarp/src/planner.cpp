#include "warp/planner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "warp/error.hpp"

namespace warp {

namespace {

// Where the output should have reached at each input bound, so that the stretch lands in
// the cheap windows: protected runs advance exactly their own length (they are copied once)
// and sit centred on where the map sends them; the free windows between two protected runs
// share the difference in proportion to their stretchability and to the map's local rate.
std::vector<double> target_positions(const Partition& p, const std::vector<double>& cost,
                                     const std::vector<bool>& is_protected,
                                     const std::vector<double>& mapped, std::size_t recovery) {
    const std::size_t J = p.window_count();
    std::vector<double> target(J + 1, 0.0);
    target[0] = 0.0;
    target[J] = mapped[J];

    // Pin every protected run [s, e): its centre goes where the map sends it.
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    for (std::size_t j = 0; j < J;) {
        if (!is_protected[j]) { ++j; continue; }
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
        if (s == 0) start = 0.0;                           // the first window starts the output
        if (e == J) start = mapped[J] - length;            // the last one ends it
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
    std::vector<Segment> merged;
    for (const Segment& s : plan.windows) {
        if (!merged.empty() && merged.back().in_begin + merged.back().length == s.in_begin)
            merged.back().length += s.length;
        else
            merged.push_back(s);
    }
    plan.windows = std::move(merged);
}

// Give every output bound a radius both neighbours can carry and the input has data for.
void assign_radii(Plan& plan, const Partition& p, std::size_t jump_radius) {
    const std::size_t K = plan.windows.size();
    std::size_t typical = 0;
    for (std::size_t r : p.radii) typical = std::max(typical, r);
    plan.radii.assign(K + 1, 0);
    for (std::size_t k = 1; k < K; ++k) {
        const Segment& a = plan.windows[k - 1];
        const Segment& b = plan.windows[k];
        const std::size_t a_end = a.in_begin + a.length;
        std::size_t r = jump_radius > 0 ? jump_radius
                                        : std::min(radius_at(p, a_end, typical), radius_at(p, b.in_begin, typical));
        r = std::min({r, a.length / 2, b.length / 2, b.in_begin, plan.input_frames - a_end});
        plan.radii[k] = r;
    }
}

// Land a protected run exactly on its target: the last jump before it (in the free span
// just copied) starts earlier or later by delta frames, as far as half of its window allows.
void snap_last_jump(Plan& plan, long delta, double share, double& out) {
    for (std::size_t k = plan.windows.size(); k-- > 1;) {
        if (!plan.is_jump(k)) continue;
        Segment& s = plan.windows[k];
        const long limit = static_cast<long>(share * static_cast<double>(s.length));
        delta = std::clamp(delta, -limit, limit);
        if (delta > 0) delta = std::min<long>(delta, static_cast<long>(s.in_begin));
        if (delta < 0) delta = -std::min<long>(-delta, static_cast<long>(s.length) - 2);
        s.in_begin = static_cast<std::size_t>(static_cast<long>(s.in_begin) - delta);
        s.length = static_cast<std::size_t>(static_cast<long>(s.length) + delta);
        out += static_cast<double>(delta);
        return;
    }
}

}  // namespace

Plan plan_warp(const Partition& input, const std::vector<double>& window_cost, const TimeMap& map,
               double rate, std::size_t output_frames, const PlannerParams& params) {
    const std::size_t J = input.window_count();
    const std::size_t N = input.frames();
    if (J == 0 || N == 0) throw Error("the input is empty");
    if (output_frames == 0) throw Error("the requested output is empty");
    if (window_cost.size() != J) throw Error("one cost per window is needed");
    if (!(rate > 0)) throw Error("the rate must be positive");

    // Where the map sends every input bound, scaled so the last bound lands on output_frames.
    const double scale = static_cast<double>(output_frames) / (map.output_seconds() * rate);
    std::vector<double> mapped(J + 1);
    for (std::size_t j = 0; j <= J; ++j)
        mapped[j] = map.output_of_input(static_cast<double>(input.bounds[j]) / rate) * rate * scale;
    mapped[J] = static_cast<double>(output_frames);

    std::vector<bool> is_protected(J);
    for (std::size_t j = 0; j < J; ++j)
        is_protected[j] = j == 0 || j + 1 == J || !(window_cost[j] < params.protect_cost);
    const std::vector<double> target = target_positions(input, window_cost, is_protected, mapped, params.recovery_frames);

    // Error diffusion: each free window is copied as often as brings the output closest to
    // its target end; protected windows exactly once.
    Plan plan;
    plan.input_frames = N;
    double out = 0.0;
    for (std::size_t j = 0; j < J; ++j) {
        const double L = static_cast<double>(input.length(j));
        long copies = 1;
        if (params.recovery_frames > 0 && j > 0 && is_protected[j] && !is_protected[j - 1])
            snap_last_jump(plan, std::lround(target[j] - out), params.max_residual_share * 2.0, out);
        if (!is_protected[j]) copies = std::max(0L, std::lround((target[j + 1] - out) / L));
        for (long c = 0; c < copies; ++c) {
            plan.windows.push_back({input.begin(j), input.length(j)});
            out += L;
        }
    }

    if (params.jump_radius > 0) merge_contiguous(plan);

    // Exact length: move the starts of the cheapest jumps, a little each.
    long residual = static_cast<long>(output_frames) - static_cast<long>(plan.output_frames());
    auto window_of = [&](std::size_t frame) {
        return static_cast<std::size_t>(std::upper_bound(input.bounds.begin(), input.bounds.end(), frame) -
                                        input.bounds.begin()) - 1;
    };
    if (residual != 0) {
        std::vector<std::size_t> jumps;
        for (std::size_t k = 1; k < plan.windows.size(); ++k)
            if (plan.is_jump(k)) jumps.push_back(k);
        std::stable_sort(jumps.begin(), jumps.end(), [&](std::size_t a, std::size_t b) {
            return window_cost[window_of(plan.windows[a].in_begin)] <
                   window_cost[window_of(plan.windows[b].in_begin)];
        });
        const long per_jump = jumps.empty() ? 0 : (std::abs(residual) + static_cast<long>(jumps.size()) - 1) /
                                                      static_cast<long>(jumps.size());
        for (std::size_t k : jumps) {
            if (residual == 0) break;
            Segment& s = plan.windows[k];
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
    }
    // Still off (few or no jumps): add one jump at the cheapest interior bound, or in the
    // middle of a one-window input, repeating or skipping exactly what is left.
    while (residual != 0) {
        std::size_t best_k = plan.windows.size() / 2;
        double best_cost = INFINITY;
        for (std::size_t k = 1; k < plan.windows.size(); ++k) {
            const double c = window_cost[window_of(plan.windows[k].in_begin)];
            if (c < best_cost) { best_cost = c; best_k = k; }
        }
        // Split output window best_k-1 (or the only window) at a point x in the input.
        std::size_t k = plan.windows.size() == 1 ? 0 : best_k - 1;
        Segment& s = plan.windows[k];
        if (residual > 0) {
            const std::size_t d = std::min<std::size_t>(static_cast<std::size_t>(residual), s.length / 2 + 1);
            const std::size_t x = s.in_begin + s.length - (s.length - d) / 2;  // jump back by d at x
            Segment first{s.in_begin, x - s.in_begin};
            Segment second{x - d, s.in_begin + s.length - (x - d)};
            plan.windows[k] = first;
            plan.windows.insert(plan.windows.begin() + static_cast<long>(k) + 1, second);
            residual -= static_cast<long>(d);
        } else {
            // Drop d frames from the middle of the longest window.
            std::size_t longest = 0;
            for (std::size_t i = 0; i < plan.windows.size(); ++i)
                if (plan.windows[i].length > plan.windows[longest].length) longest = i;
            Segment& w = plan.windows[longest];
            if (w.length < 3) throw Error("the output is too short for the input's windows");
            const std::size_t d = std::min<std::size_t>(static_cast<std::size_t>(-residual), w.length - 2);
            const std::size_t x = w.in_begin + (w.length - d) / 2;
            Segment first{w.in_begin, x - w.in_begin};
            Segment second{x + d, w.in_begin + w.length - (x + d)};
            w = first;
            plan.windows.insert(plan.windows.begin() + static_cast<long>(longest) + 1, second);
            residual += static_cast<long>(d);
        }
    }
    if (params.jump_radius > 0) merge_contiguous(plan);
    assign_radii(plan, input, params.jump_radius);
    return plan;
}

}  // namespace warp
