#include "motion/kept_turn.hpp"

#include <algorithm>
#include <cmath>

#include "core/raised_cosine.hpp"
#include "motion/forward_kinematics.hpp"
#include "warp/footfalls.hpp"

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;

long turn_channel(const MotionCurveLayout& layout, const Track& curves) {
    for (std::size_t c = 0; c < layout.curves.size() && c < curves.channels.size(); ++c)
        if (layout.curves[c].kind == CurveKind::RootTurn) return static_cast<long>(c);
    return -1;
}

// Frame t's rate turns from t to t + 1, so the last frame's leads nowhere (as total_turn_degrees).
double total_of(const std::vector<float>& turn) {
    double s = 0.0;
    for (std::size_t t = 0; t + 1 < turn.size(); ++t) s += turn[t];
    return s;
}

// Centred mean over `span` frames (fewer at the ends): the turn a step's sway rides on.
std::vector<double> slow_part(const std::vector<float>& v, std::size_t span) {
    const std::size_t n = v.size();
    std::vector<double> prefix(n + 1, 0.0), out(n, 0.0);
    for (std::size_t t = 0; t < n; ++t) prefix[t + 1] = prefix[t] + v[t];
    const std::size_t half = span / 2;
    for (std::size_t t = 0; t < n; ++t) {
        const std::size_t a = t >= half ? t - half : 0, b = std::min(n, t + half + 1);
        out[t] = (prefix[b] - prefix[a]) / static_cast<double>(b - a);
    }
    return out;
}

// 0/1 marks smoothed by a raised-cosine kernel `width` frames wide (sums to 1), so a weight
// ramps in over `width` frames centred on each edge of a marked run.
std::vector<double> smooth_marks(const std::vector<double>& marks, std::size_t width) {
    const std::size_t n = marks.size();
    if (width < 2) return marks;
    const std::vector<double> kernel = raised_cosine_kernel(width);
    const long half = static_cast<long>(width / 2);
    std::vector<double> out(n, 0.0);
    for (std::size_t t = 0; t < n; ++t) {
        double s = 0.0;
        for (std::size_t i = 0; i < width; ++i) {
            // Beyond the ends the marks continue as the end frame's.
            const long u =
                std::clamp(static_cast<long>(t) + static_cast<long>(i) - half, 0L, static_cast<long>(n) - 1);
            s += kernel[i] * marks[static_cast<std::size_t>(u)];
        }
        out[t] = s;
    }
    return out;
}

// The turn a drop lost (`removed` < 0 of it taken out: -removed added) put back where the
// turning (`slow`: its mean over a quarter cycle, so a step's sway rides on the level) is least,
// frame by frame up to one level (water filling), so its peak grows as little as it can:
// scaling the turning next to the drop instead turns there faster than the input ever does when
// the output is much shorter (a turn kept in half the frames). Per frame: the rate taken out
// (the last frame's leads nowhere and is left).
std::vector<double> turn_added_evenly(const std::vector<double>& slow, double removed) {
    const std::size_t n = slow.size();
    std::vector<double> out(n, 0.0);
    if (n < 2 || removed == 0.0) return out;
    const double sign = removed < 0.0 ? 1.0 : -1.0;  // the direction the turn is added in
    const double need = std::abs(removed);
    std::vector<double> level(slow.begin(), slow.end() - 1);
    for (double& v : level) v *= sign;
    std::sort(level.begin(), level.end());
    // The lowest k frames raised to L: k L - sum of them = need, with L below the next one.
    double below = 0.0, fill = level.back() + need / static_cast<double>(level.size());
    for (std::size_t k = 1; k <= level.size(); ++k) {
        below += level[k - 1];
        const double l = (need + below) / static_cast<double>(k);
        if (k == level.size() || l <= level[k]) {
            fill = l;
            break;
        }
    }
    for (std::size_t u = 0; u + 1 < n; ++u) out[u] = -sign * std::max(0.0, fill - sign * slow[u]);
    return out;
}

}  // namespace

void plan_sources(std::vector<std::size_t>& source, std::vector<char>& repeated, const Plan& plan,
                  std::size_t output_frames) {
    source.assign(output_frames, 0);
    repeated.assign(output_frames, 0);
    if (plan.input_frames == 0) return;
    std::vector<char> seen(plan.input_frames, 0);
    std::size_t u = 0;
    for (const OutputWindow& s : plan.windows) {
        for (std::size_t i = 0; i < s.length && u < output_frames; ++i, ++u) {
            const std::size_t f = std::min(s.in_begin + i, plan.input_frames - 1);
            source[u] = f;
            repeated[u] = seen[f];
            seen[f] = 1;
        }
    }
    for (; u < output_frames; ++u) {
        source[u] = plan.input_frames - 1;
        repeated[u] = 1;
    }
}

TurnBudget keep_input_turn(Track& out, const MotionCurveLayout& layout, const Track& in, const Plan& plan,
                           std::size_t window, const TurnBudgetParams& params) {
    constexpr double kDegreesPerRadian = 180.0 / kPi;
    TurnBudget b;
    const long c = turn_channel(layout, out);
    if (c < 0 || turn_channel(layout, in) != c) return b;
    std::vector<float>& turn = out.channels[static_cast<std::size_t>(c)];
    const std::size_t n = turn.size();
    b.input_degrees = total_of(in.channels[static_cast<std::size_t>(c)]) * kDegreesPerRadian;
    b.planned_degrees = total_of(turn) * kDegreesPerRadian;
    b.output_degrees = b.planned_degrees;
    const double excess = (b.planned_degrees - b.input_degrees) / kDegreesPerRadian;
    if (!(std::abs(excess) * kDegreesPerRadian > params.tolerance_degrees) || n < 4) return b;
    window = std::clamp<std::size_t>(window, 4, n);

    // Where the plan added or lost turning: frames shown a second time, and the frames on both
    // sides of a drop (half a window each way).
    std::vector<std::size_t> source;
    std::vector<char> repeated;
    plan_sources(source, repeated, plan, n);
    std::vector<double> marks(n, 0.0);
    for (std::size_t u = 0; u < n; ++u) marks[u] = repeated[u] ? 1.0 : 0.0;
    std::size_t at = 0;
    for (std::size_t k = 0; k < plan.windows.size(); ++k) {
        const OutputWindow& s = plan.windows[k];
        if (k > 0) {
            const OutputWindow& p = plan.windows[k - 1];
            if (s.in_begin > p.in_begin + p.length) {
                const std::size_t a = at >= window / 2 ? at - window / 2 : 0,
                                  e = std::min(n, at + window / 2);
                for (std::size_t u = a; u < e; ++u) marks[u] = 1.0;
            }
        }
        at += s.length;
    }
    // Widened by half the ramp first, so the weight is whole over every marked frame and the
    // ramps lie in the frames next to them (a copy's turn is taken out whole).
    const std::size_t ramp = window / 2;
    std::vector<double> widened = marks;
    for (std::size_t u = 0; u < n; ++u) {
        if (marks[u] == 0.0) continue;
        const std::size_t a = u >= ramp / 2 ? u - ramp / 2 : 0, e = std::min(n, u + ramp / 2 + 1);
        for (std::size_t v = a; v < e; ++v) widened[v] = 1.0;
    }
    const std::vector<double> weight = smooth_marks(widened, ramp);
    const std::vector<double> slow = slow_part(turn, window);
    double carried = 0.0;
    for (std::size_t u = 0; u + 1 < n; ++u) carried += weight[u] * slow[u];
    if (!(std::abs(carried) > 1e-9)) return b;
    const double scale = std::clamp(excess / carried, -params.max_added, params.max_removed);
    if (scale < 0.0)
        b.removed = turn_added_evenly(slow_part(turn, std::max<std::size_t>(1, window / 4)), scale * carried);
    else
        for (std::size_t u = 0; u < n; ++u) b.removed.push_back(scale * weight[u] * slow[u]);
    for (std::size_t u = 0; u < n; ++u) turn[u] = static_cast<float>(turn[u] - b.removed[u]);
    b.applied = true;
    b.scale = scale;
    b.output_degrees = total_of(turn) * kDegreesPerRadian;
    return b;
}

}  // namespace warp
