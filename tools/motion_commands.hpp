#pragma once
// The motion side of each subcommand (BVH and CSV curve files). The commands call these when
// is_motion_path(input) holds; everything motion-specific lives behind them.
#include "commands.hpp"

namespace tfwarp {

int run_stretch_motion(const StretchRequest& request);
int run_cycle_motion(const CycleRequest& request);
int run_info_motion(const InfoRequest& request);

}  // namespace tfwarp
