#include "warp/footfall_sync.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace warp {
namespace {

// How well a map places footfalls: their mean offset to the beats (infinity: not placed) and
// how many of them it leaves unanchored.
struct Placement {
    double offset = std::numeric_limits<double>::infinity();
    std::size_t unanchored = 0;
};

Placement placement_of(const BeatMap& m, const std::vector<double>& footfalls,
                       const std::vector<double>& beat_times) {
    Placement out;
    if (!m.placed) return out;
    std::vector<double> mapped;
    for (double t : footfalls) mapped.push_back(m.map.output_of_input(t));
    out.offset = mean_offset_to_beats(mapped, beat_times, m.steps == 2);
    const std::size_t anchored = m.anchors.size() * static_cast<std::size_t>(m.steps);
    out.unanchored = footfalls.size() > anchored ? footfalls.size() - anchored : 0;
    return out;
}

// How well a walk of `frames` frames, whose footfalls are the input's and then one every step,
// would be placed on the beats by a pinned map.
Placement whole_cycles_score(const std::vector<double>& footfalls, const std::vector<double>& beat_times,
                             double step_seconds, long long frames, const FootfallSyncParams& p) {
    const double seconds = static_cast<double>(frames) / p.rate;
    std::vector<double> predicted;
    for (double t : footfalls)
        if (t < seconds) predicted.push_back(t);
    while (!predicted.empty() && predicted.back() + step_seconds < seconds)
        predicted.push_back(predicted.back() + step_seconds);
    return placement_of(plan_beat_map(predicted, beat_times, seconds, p.reference_seconds, 1.0), predicted,
                        beat_times);
}

// How many cycles: the count whose predicted footfalls a pinned map places best (the stretch
// itself then runs once, for the chosen count).
long long staged_length(const std::vector<double>& footfalls, const std::vector<double>& beat_times,
                        const BeatMap& paced, const FootfallSyncParams& p, Placement& best) {
    const double cycle_seconds =
        p.cycle_frames > 0 ? p.cycle_frames / p.rate : 2.0 * paced.step_seconds;  // footfalls alternate feet
    const long long cycle = std::max<long long>(4, std::llround(cycle_seconds * p.rate));
    const auto in_frames = static_cast<long long>(p.input_frames);
    // The pace over the whole soundtrack: the paced map saw only the beats within the input's
    // length, and the tempo may change after them.
    double pace = paced.pace;
    if (beat_times.size() >= 2 && cycle_seconds > 0)
        pace = paced.beats * (beat_times.back() - beat_times.front()) /
               static_cast<double>(beat_times.size() - 1) / (paced.steps * 0.5 * cycle_seconds);
    const long long k0 = std::llround((p.reference_seconds / pace - p.input_seconds) / cycle_seconds);
    long long k = k0;
    best = Placement{};
    for (long long kk = k0 - 2; kk <= k0 + 2; ++kk) {
        const long long frames = in_frames + kk * cycle;
        if (frames < cycle + 2) continue;
        const Placement score = whole_cycles_score(footfalls, beat_times, 0.5 * cycle_seconds, frames, p);
        if (score.offset < best.offset) {
            best = score;
            k = kk;
        }
    }
    return std::max<long long>(cycle + 2, in_frames + k * cycle);
}

}  // namespace

FootfallSyncPlan plan_footfall_sync(const std::vector<double>& footfalls,
                                    const std::vector<double>& beat_times, const FootfallSyncParams& p) {
    FootfallSyncPlan plan;
    const auto falls = static_cast<std::size_t>(std::count_if(
        footfalls.begin(), footfalls.end(), [&](double t) { return t > 0 && t < p.input_seconds; }));
    if (falls < 3) {
        char buf[320];
        std::snprintf(
            buf, sizeof buf,
            "the motion has %zu footfall%s in %.2f s: a step of each foot (three footfalls) is needed "
            "to measure its walk, so its placement rests on the cycle whole cycles repeat; check the output, "
            "or give a longer capture",
            falls, falls == 1 ? "" : "s", p.input_seconds);
        plan.too_short = buf;
    }
    const double factor = p.reference_seconds / p.input_seconds;
    plan.map =
        plan_beat_map(footfalls, beat_times, p.input_seconds, p.reference_seconds, p.resample ? factor : 1.0);
    if (p.resample) return plan;
    plan.paced = plan_beat_map(footfalls, beat_times, p.input_seconds, 0.0, 1.0);
    if (!plan.paced.placed) return plan;
    Placement cycles;
    const long long staged = staged_length(footfalls, beat_times, plan.paced, p, cycles);
    if (plan.map.placed) {
        // A map pinned to the soundtrack's end may anchor only the footfalls its pace range lets
        // it reach; whole cycles first win where they would place the footfalls clearly better
        // (by 10 ms: the stretch is not worth its seams for less), or leave fewer of them off
        // the beats at no larger mean offset.
        std::vector<double> inside;
        for (double t : footfalls)
            if (t > 0 && t < p.input_seconds) inside.push_back(t);
        const Placement direct = placement_of(plan.map, inside, beat_times);
        const bool better = cycles.offset + 0.010 < direct.offset ||
                            (cycles.unanchored < direct.unanchored && cycles.offset <= direct.offset);
        if (!better || staged == static_cast<long long>(p.input_frames)) return plan;
    }
    plan.whole_cycles_first = true;
    plan.staged_frames = staged;
    return plan;
}

FootfallOffsets footfall_offsets(const std::vector<double>& input, const std::vector<double>& output,
                                 const std::vector<double>& beat_times, double factor, bool subdivide) {
    FootfallOffsets o;
    o.input_as_is = mean_offset_to_beats(input, beat_times, subdivide);
    std::vector<double> fitted;
    for (double t : input) fitted.push_back(t * factor);
    o.duration_fit_only = mean_offset_to_beats(fitted, beat_times, subdivide);
    o.output = mean_offset_to_beats(output, beat_times, subdivide);
    return o;
}

}  // namespace warp
