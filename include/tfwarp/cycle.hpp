#pragma once
// The fundamental cycle of a stream, as `tfwarp cycle` finds it: for audio a pitch period of the
// channels' mix, for motion the gait cycle of the joint group that drives it.
#include <string>
#include <vector>

#include "tfwarp/audio.hpp"
#include "tfwarp/export.hpp"
#include "tfwarp/motion.hpp"

namespace tfwarp {

struct Cycle {
    bool found = false;
    double frames = 0.0;  // samples (audio) or motion frames, to sub-frame precision
    double seconds = 0.0;
    double confidence = 0.0;  // normalised autocorrelation at the cycle, in [-1, 1]
    // Audio: a repetition beyond max_seconds clearly stronger than the best within the range
    // (then found is false: a harmonic's period inside the range would be the wrong cycle).
    double beyond_seconds = 0.0;  // 0: none
    double beyond_confidence = 0.0;
};

// Audio: searched between min_seconds and max_seconds (default 0.002 .. 0.05 s, 20 .. 500 Hz).
struct CycleSearch {
    double min_seconds = 0.0;  // 0: the default of the stream's kind
    double max_seconds = 0.0;
};

TFWARP_API Cycle find_cycle(const Audio& input, const CycleSearch& search = {});

struct GroupCycle {
    std::string name;  // joint group ("legs", "arms", ...)
    Cycle cycle;
};

struct MotionCycle {
    Cycle cycle;                // the driving group's (confidence: that group's)
    std::string driving_group;  // empty when none was found
    std::vector<GroupCycle> groups;
};

// Motion: default 0.25 .. 2.5 s.
TFWARP_API MotionCycle find_motion_cycle(const Motion& input, const CycleSearch& search = {},
                                         unsigned threads = 1);

}  // namespace tfwarp
