#pragma once
// The LCT time x frequency image of a mono stream of any length, at the pixels it is shown at.
// The stream is cut into sections, each analysed as analyse_audio does and transformed over its
// own partition, and its windows go into a TfRaster; memory is a section or two of samples and
// the raster, whatever the stream's length. A stream no longer than max_section_frames is one
// section: its image is that of the whole stream's partition.
#include <cstddef>
#include <vector>

#include "warp/audio_analysis.hpp"
#include "warp/tf_raster.hpp"

namespace warp {

class AudioTfImage {
public:
    // Sections are max_section_frames / 2 to max_section_frames long (the last one takes the
    // remainder); max_section_frames must be at least 128.
    AudioTfImage(const TfRasterParams& raster, const AudioAnalysisParams& analysis,
                 std::size_t max_section_frames);

    // The stream's next `frames` samples.
    void push(const float* mono, std::size_t frames);
    // No more samples: the last section is transformed.
    void finish();

    const TfRaster& raster() const { return raster_; }
    std::size_t windows() const { return raster_.windows(); }

private:
    void transform(std::size_t frames);  // the first `frames` samples held, as one section

    TfRaster raster_;
    AudioAnalysisParams analysis_;
    std::size_t section_;      // frames of a section but the last
    std::vector<float> held_;  // samples not yet transformed
    std::size_t offset_ = 0;   // stream frame of held_[0]
};

}  // namespace warp
