#include "preview_audio.hpp"

#include <optional>
#include <utility>

#include "audio_file_warp.hpp"
#include "av/path_extension.hpp"
#include "warp/track.hpp"

namespace tfwarp {
namespace {

class FilePreviewAudio final : public av::PreviewAudio {
public:
    FilePreviewAudio(const std::string& path, int stream) : in_(path, stream), frames_(in_.info().frames) {
        // A header's length can be an estimate (a compressed stream) or missing: the renderer
        // lays out the waveform and the video's length by it, so it is counted once.
        if (path == "-") {
            decoded_ = warp::make_track(in_.info().channels, 0, in_.info().rate);
            in_.for_each_block([this](const float* const* planar, std::size_t n) {
                for (std::size_t c = 0; c < decoded_->channels.size(); ++c)
                    decoded_->channels[c].insert(decoded_->channels[c].end(), planar[c], planar[c] + n);
            });
            frames_ = decoded_->frames();
        } else if (frames_ == 0 || !exact_length(path)) {
            frames_ = 0;
            in_.for_each_block([this](const float* const*, std::size_t n) { frames_ += n; });
        }
    }
    double rate() const override { return in_.info().rate; }
    std::size_t channels() const override { return in_.info().channels; }
    std::size_t frames() const override { return frames_; }
    std::unique_ptr<warp::AudioSource> open_pass() override {
        if (decoded_) return std::make_unique<warp::TrackSource>(*decoded_);
        return in_.open_pass();
    }

private:
    // PCM files state their length exactly; compressed ones may only estimate it.
    static bool exact_length(const std::string& path) {
        const std::string e = av::lowercase_extension(path);
        return e == "wav" || e == "flac" || e == "aif" || e == "aiff" || e == "w64" || e == "rf64" ||
               e == "caf";
    }
    AudioFileInput in_;
    std::size_t frames_ = 0;
    std::optional<warp::Track> decoded_;
};

}  // namespace

std::unique_ptr<av::PreviewAudio> open_preview_audio(const std::string& path, int stream) {
    return std::make_unique<FilePreviewAudio>(path, stream);
}

}  // namespace tfwarp
