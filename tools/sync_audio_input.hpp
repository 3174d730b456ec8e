#pragma once
// The audio inputs of `sync`, `align` and `sync --beats`, from whatever file the user has
// (libsndfile, or FFmpeg for MP4/MOV/MKV/MP3..., the audio of a video), opened to be read in
// passes block by block rather than whole. Empty and silent streams are refused, so nothing
// downstream aligns, beat-tracks or writes garbage.
#include <memory>
#include <string>

#include "audio_file_warp.hpp"
#include "progress_bar.hpp"
#include "warp/features.hpp"

namespace tfwarp {

// Throws av::Error "<path>: ..." when neither reader can read it or it has no samples, and for
// "-": these commands need the length first, and may read the file twice. `role` names it in
// the message ("guide", "dub", "input", "soundtrack").
AudioFileInput open_sync_input(const std::string& path, const std::string& role, int stream = -1);

// Throws av::Error "<path>: the <role> is silent ..." when `peak` is below warp::kSilentPeak.
void refuse_silence(const std::string& path, const std::string& role, float peak);

// Where stream_features shows how far it has read: `bar` (none: nullptr) at `done_before` +
// the seconds read so far, of `total` seconds.
struct FeatureProgress {
    ProgressBar* bar = nullptr;
    double done_before = 0, total = 0;
};

// The whole input pushed through a feature stream, read in one pass block by block (its
// samples are never all in memory), not yet finished; a silent input is refused.
std::unique_ptr<warp::FeatureStream> push_features(AudioFileInput& in, const std::string& role,
                                                   const warp::FeatureParams& params = {},
                                                   FeatureProgress progress = {});

// The feature frames of the whole input: push_features, finished.
warp::FeatureFrames stream_features(AudioFileInput& in, const std::string& role,
                                    const warp::FeatureParams& params = {}, FeatureProgress progress = {});

}  // namespace tfwarp
