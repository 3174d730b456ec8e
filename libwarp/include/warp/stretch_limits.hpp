#pragma once
// What a stretch request may ask of each kind of stream, checked the same way by every caller
// (the command line and the library): the ratios audio accepts, the narrower range in which it
// keeps its quality, and the fixed window sizes.
#include <cstddef>
#include <string>

#include "warp/stretch_target.hpp"

namespace warp {

// Accepted: a user may ask for any factor a peer stretcher takes (Rubber Band takes any ratio).
constexpr double kAudioMinRatio = 0.05, kAudioMaxRatio = 20.0;
// Kept quality: beyond these a window is repeated or dropped so often that joins are audible.
constexpr double kAudioGoodMinRatio = 0.25, kAudioGoodMaxRatio = 4.0;

// The map and exact output length for audio of known length, every ratio checked against the
// audio range and the window against the input (throws warp::Error).
StretchTarget resolve_audio_request(const StretchRequestSpec& request, std::size_t input_frames, double rate);

// A factor for a stream of unknown length (throws warp::Error outside the audio range).
void check_audio_factor(double factor);

// A fit of one stream to another's duration (`what`: "fitting A (2 s) to B (3 s)") that needs
// `factor` (throws warp::Error "<what> needs a factor F, outside the supported ..." outside the
// audio range).
void check_audio_fit(double factor, const std::string& what);

// A fixed window (> 0) of at least 2 frames and at most the input's length (unknown: 0).
void check_audio_window(long long window, std::size_t input_frames);

// Motion windows need at least 4 frames, as a cycle does.
void check_motion_window(long long window, std::size_t input_frames);

// The warning to give when the ratios [lowest, highest] leave the good range ("" inside it);
// `what` names the request ("--factor 8").
std::string audio_quality_warning(const std::string& what, double lowest, double highest);

// The same for a resolved request: its time map's local rates when it has one (`map_name`
// non-empty), else the factor when given, else the overall ratio.
std::string audio_quality_warning(const StretchRequestSpec& request, const StretchTarget& target,
                                  std::size_t input_frames);

}  // namespace warp
