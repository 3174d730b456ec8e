#include "worker_threads.hpp"

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace tfwarp {

unsigned usable_cores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return static_cast<unsigned>(CPU_COUNT(&set));
    return std::max(1u, std::thread::hardware_concurrency());
}

unsigned threads_or_default(unsigned requested) {
    if (requested > 0) return requested;
    const long cores = usable_cores();
    double load = 0.0;
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
        if (std::fscanf(f, "%lf", &load) != 1) load = 0.0;
        std::fclose(f);
    }
    const long busy = std::lround(std::max(0.0, load));
    return static_cast<unsigned>(std::clamp(cores - busy + 1, 1L, cores));
}

void add_threads_option(CLI::App* cmd, unsigned& threads) {
    cmd->add_option("--threads", threads,
                    "threads (default: the cores of the CPU set that the load average leaves idle; "
                    "1 inside batch); the output is the same for any count")
        ->type_name("N")
        ->check(CLI::Range(1u, 256u));
}

}  // namespace tfwarp
