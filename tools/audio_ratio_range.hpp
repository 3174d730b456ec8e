#pragma once
// The ratios of output to input duration that audio accepts, and the narrower range in which it
// keeps its quality. Outside that range the command still runs, with one warning line.
#include <cstddef>
#include <optional>
#include <string>

#include "commands.hpp"
#include "stretch_target.hpp"

namespace tfwarp {

// Accepted: a user may ask for any factor a peer stretcher takes (Rubber Band takes any ratio).
constexpr double kAudioMinRatio = 0.05, kAudioMaxRatio = 20.0;
// Kept quality: beyond these a window is repeated or dropped so often that joins are audible.
constexpr double kAudioGoodMinRatio = 0.25, kAudioGoodMaxRatio = 4.0;

// Prints one warning line on stderr when [lowest, highest] (the overall ratio, or the local
// rates of a time map) leaves the good range; `what` names the request ("--factor 8").
void warn_when_audio_quality_degrades(const std::string& what, double lowest, double highest);

// The same for what `stretch` resolved: its time map's local rates, or the overall ratio of the
// target (none: a stream of unknown length, stretched by --factor).
void warn_when_audio_stretch_degrades(const StretchRequest& request,
                                      const std::optional<StretchTarget>& target, std::size_t input_frames);

}  // namespace tfwarp
