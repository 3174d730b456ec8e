#include "motion/gait_cycles.hpp"

#include <cmath>
#include <string>

namespace warp {
namespace {

// The weighted mean confidence of the group's curves at `lag`.
double support_at(const ChannelGroup& g, const Track& curves, const std::vector<double>& weight, double lag) {
    double sum = 0.0, weights = 0.0;
    for (std::size_t c : g.channels) {
        const double w = c < weight.size() ? weight[c] : 0.0;
        if (!(w > 0.0)) continue;
        sum += w * confidence_at_lag(curves.channels[c].data(), curves.frames(), lag);
        weights += w;
    }
    return weights > 0.0 ? sum / weights : 0.0;
}

bool near(double frames, double period, double share) { return std::abs(frames - period) <= share * period; }

}  // namespace

bool swings_once_a_cycle(const ChannelGroup& group) { return group.name.find("arm") != std::string::npos; }

void relate_to_gait(std::vector<GroupCycle>& groups, double gait_frames, const Track& curves,
                    const std::vector<double>& weight, const GaitRelationParams& params) {
    if (!(gait_frames > 0.0)) return;
    const double n = static_cast<double>(curves.frames());
    for (GroupCycle& gc : groups) {
        if (gc.group.is_leg || gc.group.channels.empty()) continue;
        const bool arm = swings_once_a_cycle(gc.group);
        const double half = 0.5 * gait_frames;
        const Cycle& own = gc.cycle;
        if (own.found &&
            (near(own.frames, gait_frames, params.agree) || (!arm && near(own.frames, half, params.agree))))
            continue;
        // Two periods of a lag must fit for the autocorrelation to measure it.
        const double at_gait =
            2.0 * gait_frames <= n ? support_at(gc.group, curves, weight, gait_frames) : 0.0;
        const double at_half = !arm && half >= 2.0 ? support_at(gc.group, curves, weight, half) : 0.0;
        double lag = 0.0, support = 0.0;
        GaitRelation relation = GaitRelation::Own;
        if (!arm && at_half >= params.min_support && at_half >= params.half_share * at_gait) {
            lag = half, support = at_half, relation = GaitRelation::HalfGait;
        } else if (at_gait >= params.min_support) {
            lag = gait_frames, support = at_gait, relation = GaitRelation::Gait;
        }
        if (relation == GaitRelation::Own) continue;
        gc.own_frames = own.frames;
        gc.relation = relation;
        gc.cycle.found = true;
        gc.cycle.frames = lag;
        gc.cycle.seconds = lag / curves.rate;
        gc.cycle.confidence = support;
        gc.cycle.closing = false;
    }
}

}  // namespace warp
