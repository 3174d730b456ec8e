#pragma once
// The one warning line audio gives outside the ratios where it keeps its quality (the ranges
// and the wording are the engine's, warp/stretch_limits.hpp, shared with the library).
#include <cstddef>
#include <optional>
#include <string>

#include "commands.hpp"
#include "stretch_target.hpp"
#include "warp/stretch_limits.hpp"

namespace tfwarp {

using warp::kAudioMaxRatio;
using warp::kAudioMinRatio;

// Prints one warning line on stderr when the ratios [lowest, highest] leave the good range;
// `what` names them ("the factor 8").
void warn_audio_quality(const std::string& what, double lowest, double highest);

// Prints one warning line on stderr when what `stretch` resolved leaves the good range: its
// time map's local rates, its factor, or the overall ratio of the target (none: a stream of
// unknown length, stretched by --factor).
void warn_when_audio_stretch_degrades(const StretchRequest& request,
                                      const std::optional<StretchTarget>& target, std::size_t input_frames);

}  // namespace tfwarp
