#include "sync_audio_input.hpp"

#include "av/error.hpp"
#include "warp/error.hpp"

namespace tfwarp {

AudioFileInput open_sync_input(const std::string& path, const std::string& role, int stream) {
    if (path == "-")
        throw av::Error("-: the " + role +
                        " must be a file, not standard input (its length is needed first, "
                        "and it may be read twice)");
    AudioFileInput in(path, stream);
    if (in.info().frames == 0) throw av::Error(path + ": the " + role + " has no samples");
    return in;
}

void refuse_silence(const std::string& path, const std::string& role, float peak) {
    try {
        warp::refuse_silence(peak, role);
    } catch (const warp::Error& e) {
        throw av::Error(path + ": " + e.what());
    }
}

std::unique_ptr<warp::FeatureStream> push_features(AudioFileInput& in, const std::string& role,
                                                   const warp::FeatureParams& params,
                                                   FeatureProgress progress) {
    const av::AudioInfo& info = in.info();
    auto features = std::make_unique<warp::FeatureStream>(info.channels, info.frames, info.rate, params);
    std::size_t read = 0;
    const float peak = in.for_each_block([&](const float* const* planar, std::size_t frames) {
        features->push(planar, frames);
        read += frames;
        if (progress.bar)
            progress.bar->update(progress.done_before + static_cast<double>(read) / info.rate,
                                 progress.total);
    });
    refuse_silence(in.path(), role, peak);
    return features;
}

warp::FeatureFrames stream_features(AudioFileInput& in, const std::string& role,
                                    const warp::FeatureParams& params, FeatureProgress progress) {
    return push_features(in, role, params, progress)->finish();
}

}  // namespace tfwarp
