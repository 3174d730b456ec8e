#pragma once
// The cycles of the groups that do not set the window, read against the gait. A walk's arms swing
// once a gait cycle; its spine and head move once a cycle or once a step (half of it). A group's
// own strongest lag can be a harmonic of that (an arm's elbow flexing three times a stride, the
// spine's twist and bob together), a third of the gait cycle or so, which is not how the body
// moves. Where the group's own cycle is none of the periods it may have and the autocorrelation
// of its curves supports one, that period is reported instead, marked as read from the gait.
#include <cstddef>
#include <vector>

#include "warp/motion_warp.hpp"
#include "warp/track.hpp"

namespace warp {

struct GaitRelationParams {
    double agree = 0.08;       // a cycle within this share of a period is that period
    double half_share = 0.9;   // half the gait wins when it is supported this well against the gait
    double min_support = 0.4;  // the least support (weighted confidence at the lag) accepted
};

// True for groups that swing once a gait cycle only (arms); the others may move once a step.
bool swings_once_a_cycle(const ChannelGroup& group);

// groups: every group's own cycle (GroupCycle::cycle); those that are not legs are related to
// gait_frames. weight: per curve channel, how much it counts in a group's support (0: not
// moving). The legs, and every group when gait_frames is 0, are left as they are.
void relate_to_gait(std::vector<GroupCycle>& groups, double gait_frames, const Track& curves,
                    const std::vector<double>& weight, const GaitRelationParams& params = {});

}  // namespace warp
