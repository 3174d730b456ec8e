#pragma once
// The one planner for every stream (design §4): given the input's partition, a cost per window
// of being repeated or dropped, and a TimeMap, choose the output windows so that the output
// follows the map and has exactly the requested length, taking the stretch where the cost is
// lowest. Equal costs give the paper's uniform replication.
#include <cstddef>
#include <vector>

#include "warp/partition.hpp"
#include "warp/plan.hpp"
#include "warp/time_map.hpp"

namespace warp {

struct PlannerParams {
    // Windows with cost >= protect_cost are never repeated or dropped (onsets in audio, one-off
    // events such as a turn, a stop or a jump in motion). Edge windows are always protected.
    double protect_cost = 1.0;
    // Largest share of a window's length by which the exact-length correction may move one
    // jump (the rest goes to other jumps, or to a new jump at the cheapest bound).
    double max_residual_share = 0.25;
};

// window_cost: one value per input window, 0 = repeat freely, >= protect_cost = never.
// Throws warp::Error when the request cannot be met (no interior window may be repeated or
// dropped but the length must change).
Plan plan_warp(const Partition& input, const std::vector<double>& window_cost, const TimeMap& map,
               double rate, std::size_t output_frames, const PlannerParams& params = {});

}  // namespace warp
