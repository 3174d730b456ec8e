#include "motion/steadiest_run.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "warp/error.hpp"

namespace warp {

std::size_t steadiest_run_start(const PoseDistance& distance, std::size_t cycle, std::size_t frames) {
    const std::size_t n = distance.frames();
    if (frames == 0 || frames >= n) throw Error("internal error: a run must be shorter than the clip");
    const std::size_t middle = (n - frames) / 2;
    if (cycle == 0 || cycle + 1 >= n) return middle;
    // Frame t against t + cycle (radius 1: frames t - 1 and t), so every frame pair is read once.
    const std::vector<double> ahead = distance.squared_mismatch_at_lag(cycle, 1);
    std::vector<double> unlike(n, INFINITY);
    double worst = 0.0;
    for (std::size_t t = 0; t < n; ++t) {
        const double later = ahead[t];
        const double earlier = t >= cycle ? ahead[t - cycle] : INFINITY;
        unlike[t] = std::min(later, earlier);
        if (std::isfinite(unlike[t])) worst = std::max(worst, unlike[t]);
    }
    // A frame with no partner a cycle away counts as the least steady one seen.
    for (double& u : unlike)
        if (!std::isfinite(u)) u = worst;
    double sum = 0.0;
    for (std::size_t t = 0; t < frames; ++t) sum += unlike[t];
    std::size_t best = 0;
    double best_sum = sum;
    for (std::size_t s = 1; s + frames <= n; ++s) {
        sum += unlike[s + frames - 1] - unlike[s - 1];
        const auto off = [&](std::size_t a) { return a > middle ? a - middle : middle - a; };
        const double tie = 1e-9 * std::max(1.0, best_sum);
        if (sum < best_sum - tie || (sum <= best_sum + tie && off(s) < off(best))) {
            best = s;
            best_sum = std::min(sum, best_sum);
        }
    }
    return best;
}

Plan steadiest_run_plan(const PoseDistance& distance, std::size_t cycle, std::size_t frames) {
    Plan plan;
    plan.input_frames = distance.frames();
    plan.windows.push_back({steadiest_run_start(distance, cycle, frames), frames});
    plan.radii.assign(2, 0);
    return plan;
}

}  // namespace warp
