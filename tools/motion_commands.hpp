#pragma once
// The motion side of each subcommand (BVH and CSV curve files). The commands call these when
// is_motion_path(input) holds; everything motion-specific lives behind them.
#include <cstddef>
#include <string>

#include "commands.hpp"

namespace tfwarp {

struct LoopRequest {
    std::string input, output;
    long long cycles = 2;         // whole cycles in the loop, 1 .. 1000 (checked by the option)
    std::string root = "travel";  // travel | inplace
    long long window = 0;         // > 0: cycle length in frames (needed when none is found)
    std::string groups;           // joint groups JSON, empty = automatic
    std::string feet = "lock";    // lock | free (planted feet held at the wrap and joins)
    unsigned threads = 0;         // --threads; 0 = threads_or_default
};

// output_frames, when given: the length written.
int run_stretch_motion(const StretchRequest& request, std::size_t* output_frames = nullptr);
int run_cycle_motion(const CycleRequest& request);
int run_info_motion(const InfoRequest& request);
int run_loop_motion(const LoopRequest& request);

RunCommand add_loop_command(CLI::App& app);

}  // namespace tfwarp
