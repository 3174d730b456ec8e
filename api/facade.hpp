#pragma once
// What the api/ files share: the engine's and the formats' exceptions turned into the public
// ones at the library's edge, and the conversions between public and engine types.
#include <utility>

#include "av/error.hpp"
#include "tfwarp/audio.hpp"
#include "tfwarp/error.hpp"
#include "tfwarp/time_map.hpp"
#include "warp/error.hpp"
#include "warp/stretch_target.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace tfwarp {

struct TimeMap::Impl {
    warp::TimeMap map;
};

// Runs `body`, rethrowing warp::Error as Error and av::Error as FileError (same message).
template <typename Body>
auto translate_errors(Body&& body) -> decltype(body()) {
    try {
        return body();
    } catch (const av::Error& e) {
        throw FileError(e.what());
    } catch (const warp::Error& e) {
        throw Error(e.what());
    }
}

inline TimeMap wrap_map(warp::TimeMap map) {
    return TimeMap(std::make_unique<TimeMap::Impl>(TimeMap::Impl{std::move(map)}));
}

// The buffer as the engine's Track; throws Error for no channels, no frames, unequal channels
// or a rate that is not a positive finite number.
warp::Track track_of(const Audio& audio, const char* what = "the input");

// The request as `tfwarp stretch` makes it from its options (the time map named "time_map" in
// messages).
warp::StretchRequestSpec spec_of(const StretchTarget& target, std::size_t window = 0);

// The map and exact output length for an audio input, checked as the command checks them.
warp::StretchTarget resolve_audio_target(const StretchTarget& target, std::size_t input_frames, double rate,
                                         std::size_t window);

}  // namespace tfwarp
