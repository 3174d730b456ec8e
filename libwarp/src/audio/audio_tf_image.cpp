#include "warp/audio_tf_image.hpp"

#include <algorithm>

#include "warp/lct.hpp"
#include "warp/track.hpp"

namespace warp {

AudioTfImage::AudioTfImage(const TfRasterParams& raster, const AudioAnalysisParams& analysis,
                           std::size_t max_section_frames)
    : raster_(raster), analysis_(analysis), section_(std::max<std::size_t>(64, max_section_frames / 2)) {}

void AudioTfImage::push(const float* mono, std::size_t frames) {
    held_.insert(held_.end(), mono, mono + frames);
    // A section is cut only once more than one more is held, so the last section is never
    // shorter than a section.
    while (held_.size() > 2 * section_) transform(section_);
}

void AudioTfImage::finish() {
    if (!held_.empty()) transform(held_.size());
}

void AudioTfImage::transform(std::size_t frames) {
    Track t;
    t.rate = raster_.params().rate;
    t.channels.emplace_back(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(frames));
    held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(frames));
    if (frames >= 64) {
        const AudioAnalysis a = analyse_audio(t, analysis_);
        const std::vector<double> signal(t.channels[0].begin(), t.channels[0].end());
        t.channels.clear();
        raster_.add_image(lct_forward(signal.data(), a.partition), offset_);
    }
    offset_ += frames;
}

}  // namespace warp
