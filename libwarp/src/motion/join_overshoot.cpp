#include "motion/join_overshoot.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel_for.hpp"

namespace warp {

namespace {

// A fold may pass the input's range by this share of the channel's whole range before its
// aliasing is scaled down. The channels are scaled apart, so scaling also pulls a leg's joints
// out of the step the aliasing keeps them in: with no slack, planted feet slid further at the
// joins of the walk-and-turn clip than the foot lock could take back (bench/motion.py).
constexpr double kSlack = 0.01;

// One jump of the plan: output frame s of its bound, fold radius, the end e of the window before
// and the start b of the window after, in the input.
struct Join {
    std::size_t s = 0, radius = 0, e = 0, b = 0;
};

std::vector<Join> joins_of(const Plan& plan) {
    std::vector<Join> out;
    std::size_t s = 0;
    for (std::size_t k = 0; k < plan.windows.size(); ++k) {
        if (k > 0 && plan.is_jump(k) && plan.radii[k] > 0 && plan.windows[k].offset == 0.0 &&
            plan.windows[k - 1].offset == 0.0)
            out.push_back({s, plan.radii[k], plan.windows[k - 1].in_begin + plan.windows[k - 1].length,
                           plan.windows[k].in_begin});
        s += plan.windows[k].length;
    }
    return out;
}

// The input's lowest and highest value over frames f - 1 .. f + 1 (those that exist).
void widen(double& lo, double& hi, const std::vector<float>& x, long f) {
    const long n = static_cast<long>(x.size());
    for (long g = std::max(0L, f - 1); g <= std::min(n - 1, f + 1); ++g) {
        lo = std::min(lo, static_cast<double>(x[static_cast<std::size_t>(g)]));
        hi = std::max(hi, static_cast<double>(x[static_cast<std::size_t>(g)]));
    }
}

// The aliasing of one channel at one join, output frames s - r .. s + r - 1 in order, and the
// crossfade it is added to; empty when the fold reads past the input (none that check_plan
// accepts).
struct JoinFold {
    std::vector<double> fade, alias, lo, hi;
};
JoinFold fold_at(const std::vector<float>& x, const Join& j, const BellTable& bell) {
    const std::size_t r = j.radius;
    const long e = static_cast<long>(j.e), b = static_cast<long>(j.b), lr = static_cast<long>(r);
    const long n = static_cast<long>(x.size());
    JoinFold f;
    if (std::min(e, b) < lr || std::max(e, b) + lr > n) return f;
    f.fade.resize(2 * r);
    f.alias.resize(2 * r);
    f.lo.assign(2 * r, INFINITY);
    f.hi.assign(2 * r, -INFINITY);
    auto at = [&](long g) { return static_cast<double>(x[static_cast<std::size_t>(g)]); };
    for (std::size_t k = 0; k < r; ++k) {
        const double rise = bell.rise[k], fall = bell.fall[k];
        const long lk = static_cast<long>(k);
        // After the join (s + k, index r + k) and before it (s - 1 - k, index r - 1 - k).
        const std::size_t after = r + k, before = r - 1 - k;
        f.fade[after] = rise * rise * at(b + lk) + fall * fall * at(e + lk);
        f.alias[after] = rise * fall * (at(b - 1 - lk) - at(e - 1 - lk));
        f.fade[before] = rise * rise * at(e - 1 - lk) + fall * fall * at(b - 1 - lk);
        f.alias[before] = rise * fall * (at(b + lk) - at(e + lk));
        widen(f.lo[after], f.hi[after], x, e + lk);
        widen(f.lo[after], f.hi[after], x, b + lk);
        widen(f.lo[before], f.hi[before], x, e - 1 - lk);
        widen(f.lo[before], f.hi[before], x, b - 1 - lk);
    }
    return f;
}

// The largest factor <= 1 of the aliasing that keeps every frame of the fold within [lo, hi]
// widened by `slack` each way.
double fold_scale(const JoinFold& f, double slack) {
    double scale = 1.0;
    for (std::size_t i = 0; i < f.fade.size(); ++i) {
        const double z = f.fade[i], d = f.alias[i], hi = f.hi[i] + slack, lo = f.lo[i] - slack;
        if (z + d > hi && d > 0.0) scale = std::min(scale, std::max(0.0, (hi - z) / d));
        if (z + d < lo && d < 0.0) scale = std::min(scale, std::max(0.0, (lo - z) / d));
    }
    return scale;
}

}  // namespace

std::vector<JoinCorrection> join_overshoot_corrections(const Track& input, const Plan& plan, BellShape shape,
                                                       unsigned threads) {
    const std::vector<Join> joins = joins_of(plan);
    if (joins.empty()) return {};
    std::size_t widest = 0;
    for (const Join& j : joins) widest = std::max(widest, j.radius);
    std::vector<BellTable> tables(widest + 1);  // by radius
    for (const Join& j : joins)
        if (tables[j.radius].radius != j.radius) tables[j.radius] = make_bell_table(shape, j.radius);
    const std::size_t C = input.channel_count();
    std::vector<std::vector<double>> scale(C, std::vector<double>(joins.size(), 1.0));
    parallel_for(C, std::max(1u, threads), [&](std::size_t c, std::size_t) {
        const std::vector<float>& x = input.channels[c];
        if (x.empty()) return;
        const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
        const double slack = kSlack * (static_cast<double>(*hi) - *lo);
        for (std::size_t i = 0; i < joins.size(); ++i) {
            const JoinFold f = fold_at(x, joins[i], tables[joins[i].radius]);
            if (!f.fade.empty()) scale[c][i] = fold_scale(f, slack);
        }
    });
    std::vector<JoinCorrection> out;
    for (std::size_t c = 0; c < C; ++c)
        for (std::size_t i = 0; i < joins.size(); ++i) {
            if (!(scale[c][i] < 1.0 - 1e-9)) continue;
            const JoinFold f = fold_at(input.channels[c], joins[i], tables[joins[i].radius]);
            if (f.fade.empty()) continue;
            JoinCorrection jc;
            jc.channel = c;
            jc.first = joins[i].s - joins[i].radius;
            for (double a : f.alias) jc.delta.push_back(static_cast<float>(-(1.0 - scale[c][i]) * a));
            out.push_back(std::move(jc));
        }
    return out;
}

void apply_join_corrections(Track& output, const std::vector<JoinCorrection>& corrections) {
    for (const JoinCorrection& jc : corrections) {
        if (jc.channel >= output.channel_count()) continue;
        std::vector<float>& y = output.channels[jc.channel];
        for (std::size_t i = 0; i < jc.delta.size() && jc.first + i < y.size(); ++i)
            y[jc.first + i] += jc.delta[i];
    }
}

}  // namespace warp
