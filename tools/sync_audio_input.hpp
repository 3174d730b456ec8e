#pragma once
// Audio for `sync` and `align` from whatever file the user has, through av::read_audio_any
// (libsndfile first, keeping the sample format for writing back; then FFmpeg for MP4/MOV/MKV/
// MP3..., the audio of a video).
// Empty and silent streams are refused here, so nothing downstream aligns or writes garbage.
#include <string>

#include "av/audio_file.hpp"
#include "warp/track.hpp"

namespace tfwarp {

// Below this peak (-80 dBFS) an input counts as silent: nothing to align, sync or beat-match.
constexpr float kSilentPeak = 1e-4f;

struct SyncAudio {
    warp::Track track;
    av::AudioFormat format;     // sndfile_format 0 when decoded by FFmpeg
    std::string decoder;        // "libsndfile" or the FFmpeg codec name
};

// Throws av::Error "<path>: ..." when neither reader can read it, it has no samples, or it is
// silent (peak below -80 dBFS), naming `role` ("guide", "dub", "input").
SyncAudio read_sync_audio(const std::string& path, const std::string& role);

// Peak absolute sample over all channels.
float peak_level(const warp::Track& track);

}  // namespace tfwarp
