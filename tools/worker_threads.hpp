#pragma once
// How many threads a command uses. One rule for every command (audio sections, motion joints
// and text): what the user asks with --threads, else the cores this process may run on that
// other processes are not already keeping busy. `tfwarp batch` passes --threads 1 to each job,
// since its jobs already share the cores.
#include <CLI/CLI.hpp>

namespace tfwarp {

// The cores of this process's CPU set (a cluster job or `taskset` narrows it below the
// machine's), at least 1.
unsigned usable_cores();

// `requested` when > 0; else the usable cores less those the 1-minute load average keeps busy
// (at least 1): on a loaded machine a second thread only shares a core, costs CPU and saves no
// wall time (60 s audio stretch at load 5-7 on 2 cores: CPU 0.093 -> 0.110 s, wall 0.17 -> 0.20 s).
unsigned threads_or_default(unsigned requested);

// The --threads option of a command (the output is the same for any count).
void add_threads_option(CLI::App* cmd, unsigned& threads);

}  // namespace tfwarp
