#pragma once
// An output shorter than one cycle cannot drop whole cycles: it is a run of consecutive input
// frames, taken where the motion is steadiest, so that a request below one cycle shows the
// walking itself (not a standing start, a stop or a turn) with no seam at all.
#include <cstddef>

#include "motion/motion_partition.hpp"
#include "warp/plan.hpp"

namespace warp {

// The first frame of the run of `frames` frames (< distance.frames()) where the pose is most
// like itself one `cycle` earlier or later, summed over the run; ties go to the run nearest the
// clip's middle. A clip too short to compare any frame one cycle away gives its middle run.
std::size_t steadiest_run_start(const PoseDistance& distance, std::size_t cycle, std::size_t frames);

// The plan of that run: one window, no fold.
Plan steadiest_run_plan(const PoseDistance& distance, std::size_t cycle, std::size_t frames);

}  // namespace warp
