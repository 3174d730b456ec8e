#pragma once
// A public Motion is an av::MotionClip: what the writer needs beside the engine's channels.
#include "av/motion_clip.hpp"
#include "tfwarp/motion.hpp"

namespace tfwarp {

struct Motion::Impl {
    av::MotionClip clip;
};

}  // namespace tfwarp
