#pragma once
// The audio that goes into a film, on the film's timeline (0 = its first video frame): a
// film's own streams decoded and placed by their start times, other audio read whole, and a
// track warped by a map to an exact length.
#include <cstddef>
#include <string>
#include <vector>

#include "audio_file_warp.hpp"
#include "av/film.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace tfwarp {

// Every audio stream of `path` (ffprobe's numbering) with its language tag.
struct FilmAudioStream {
    int index = 0;
    std::string language;
};
std::vector<FilmAudioStream> film_audio_streams(const std::string& path);

// Stream `index` of `path` decoded and moved onto film time: a stream that starts after the
// picture gets silence in front, one that starts before it loses its head.
warp::Track film_audio_on_film_time(const std::string& path, int index, double video_start_seconds);

// Every sample of `in`, in one pass.
warp::Track read_whole(AudioFileInput& in);

// `track` shifted by `seconds` (later when positive) and cut or padded to `frames`.
void place_track(warp::Track& track, double seconds, std::size_t frames);

// `in` warped by the engine along `map` (its seconds -> output seconds) to exactly `frames`;
// with `varispeed`, played at the map's speed instead (the pitch follows, `sync --method resample`).
warp::Track warp_track(const warp::Track& in, const warp::TimeMap& map, std::size_t frames, unsigned threads,
                       bool varispeed = false);

}  // namespace tfwarp
