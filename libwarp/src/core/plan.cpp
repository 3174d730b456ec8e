#include "warp/plan.hpp"

#include <cmath>
#include <string>

#include "warp/partition.hpp"

namespace warp {

std::size_t Plan::output_frames() const {
    std::size_t n = 0;
    for (const OutputWindow& s : windows) n += s.length;
    return n;
}

bool Plan::is_jump(std::size_t k) const {
    return k > 0 && k < windows.size() &&
           (windows[k].in_begin != windows[k - 1].in_begin + windows[k - 1].length ||
            windows[k].offset != windows[k - 1].offset);
}

std::size_t Plan::jump_count() const {
    std::size_t n = 0;
    for (std::size_t k = 1; k < windows.size(); ++k) n += is_jump(k) ? 1 : 0;
    return n;
}

std::string check_plan(const Plan& plan) {
    const std::size_t K = plan.windows.size();
    if (plan.radii.size() != K + 1) return "a plan needs one radius per output bound";
    if (K > 0 && (plan.radii.front() != 0 || plan.radii.back() != 0))
        return "the outer radii of a plan must be 0";
    for (std::size_t k = 0; k < K; ++k) {
        const OutputWindow& s = plan.windows[k];
        const std::string w = "output window " + std::to_string(k);
        if (s.length == 0) return w + " is empty";
        if (!(std::abs(s.offset) <= 0.5)) return w + ": its sub-sample offset is not within half a frame";
        if (plan.radii[k] + plan.radii[k + 1] > s.length) return w + ": radii exceed its length";
        if (s.in_begin < plan.radii[k]) return w + " folds before the input's start";
        if (s.in_begin + s.length + plan.radii[k + 1] > plan.input_frames)
            return w + " folds past the input's end";
    }
    return {};
}

Plan make_identity_plan(const Partition& p) {
    Plan plan;
    plan.input_frames = p.frames();
    for (std::size_t j = 0; j < p.window_count(); ++j) plan.windows.push_back({p.begin(j), p.length(j)});
    plan.radii = p.radii;
    if (plan.windows.empty()) plan.radii = {0};
    return plan;
}

}  // namespace warp
