#pragma once
// tfwarp's public interface: everything a program needs, in one include.
#include "tfwarp/align.hpp"
#include "tfwarp/audio.hpp"
#include "tfwarp/audio_file.hpp"
#include "tfwarp/cycle.hpp"
#include "tfwarp/error.hpp"
#include "tfwarp/motion.hpp"
#include "tfwarp/stream_stretcher.hpp"
#include "tfwarp/time_map.hpp"
#include "tfwarp/version.hpp"
