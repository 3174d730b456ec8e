#include "motion/heading.hpp"

#include <cstddef>

namespace warp {

double total_turn_degrees(const MotionCurveLayout& layout, const Track& curves) {
    constexpr double kDegreesPerRadian = 57.29577951308232;
    double radians = 0.0;
    for (std::size_t c = 0; c < layout.curves.size() && c < curves.channels.size(); ++c) {
        if (layout.curves[c].kind != CurveKind::RootTurn) continue;
        // Frame t's value turns from frame t to t + 1; the last frame's leads nowhere.
        const std::vector<float>& turn = curves.channels[c];
        for (std::size_t t = 0; t + 1 < turn.size(); ++t) radians += turn[t];
    }
    return radians * kDegreesPerRadian;
}

}  // namespace warp
