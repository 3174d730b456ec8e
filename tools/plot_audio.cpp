#include "plot_audio.hpp"

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "audio_file_warp.hpp"
#include "av/error.hpp"
#include "warp/audio_tf_image.hpp"
#include "warp/channel_mix.hpp"
#include "warp/column_envelope.hpp"

namespace tfwarp {
namespace {

// Sample ranges of the envelope's pixel columns, as av's drawing spreads samples over them.
warp::ColumnRanges envelope_ranges(const PlotReduction& r, double rate) {
    warp::ColumnRanges ranges;
    const int columns = static_cast<int>(r.axes_width);
    const double x1 = r.x_to > r.x_from ? r.x_to : r.x_from + 1;
    for (int c = 0; c < columns; ++c) {
        const av::SampleSpan s = av::envelope_column_span(c, r.axes_width, r.x_from, x1, 0.0, 1.0 / rate);
        ranges.begin.push_back(static_cast<std::size_t>(s.begin));
        ranges.end.push_back(static_cast<std::size_t>(std::max(s.begin, s.end)));
    }
    return ranges;
}

using Block = std::function<void(const float* const* planar, std::size_t frames)>;
// One pass over a stream of `channels` channels: calls its argument with every block in order.
using Pass = std::function<void(const Block&)>;

// Every frame read once, mixed to mono block by block and handed to each reduction.
PlotAudio read_reduced(const Pass& pass, std::size_t channels, double rate, std::size_t max_frames,
                       const PlotReduction& r) {
    PlotAudio a;
    a.rate = rate;
    std::optional<warp::ColumnEnvelope> envelope;
    if (r.envelope) envelope.emplace(envelope_ranges(r, a.rate));
    std::unique_ptr<warp::AudioTfImage> tf;
    if (r.tf) {
        warp::TfRasterParams rp{r.tf_size.width, r.tf_size.height, r.x_to, a.rate, r.max_frequency};
        warp::AudioAnalysisParams ap;
        ap.fixed_window = static_cast<std::size_t>(std::max(0LL, r.window));
        tf = std::make_unique<warp::AudioTfImage>(rp, ap, max_frames);
    }
    std::vector<float> block_mono;
    pass([&](const float* const* planar, std::size_t frames) {
        block_mono.clear();
        warp::append_mono_mix(block_mono, planar, channels, frames);
        const std::size_t keep = std::min(frames, max_frames - std::min(max_frames, a.total_frames));
        a.mono.insert(a.mono.end(), block_mono.begin(),
                      block_mono.begin() + static_cast<std::ptrdiff_t>(keep));
        a.total_frames += frames;
        if (envelope) envelope->add(block_mono.data(), frames);
        if (tf) tf->push(block_mono.data(), frames);
    });
    if (envelope) a.low = envelope->low(), a.high = envelope->high();
    if (envelope)
        for (std::size_t c = 0; c < envelope->columns(); ++c) a.filled.push_back(envelope->filled(c) ? 1 : 0);
    if (tf) {
        tf->finish();
        a.tf_image = tf->raster().magnitudes();
        a.tf_windows = tf->windows();
    }
    return a;
}

}  // namespace

PlotAudio read_plot_audio(const std::string& path, int stream, std::size_t max_frames,
                          const PlotReductionFor& reduce) {
    AudioFileInput in(path, stream);
    const double rate = in.info().rate;
    std::size_t frames = in.info().frames;
    if (frames == 0 && path == "-") {
        // Standard input of unknown length cannot be read twice: its mix is held, then reduced.
        std::vector<float> mono;
        in.for_each_block([&](const float* const* planar, std::size_t n) {
            warp::append_mono_mix(mono, planar, in.info().channels, n);
        });
        if (mono.empty()) throw av::Error(path + ": contains no audio samples");
        const Pass held = [&](const Block& block) {
            for (std::size_t at = 0; at < mono.size(); at += av::AudioReader::block_frames()) {
                const float* p = mono.data() + at;
                block(&p, std::min(av::AudioReader::block_frames(), mono.size() - at));
            }
        };
        return read_reduced(held, 1, rate, max_frames, reduce(static_cast<double>(mono.size()) / rate, rate));
    }
    if (frames == 0) in.for_each_block([&](const float* const*, std::size_t n) { frames += n; });
    const Pass file = [&](const Block& block) { in.for_each_block(block); };
    // A header's length can be an estimate (a compressed stream): the reading that differs is
    // done again with the length it found, so the view ends where the samples do.
    for (int pass = 0;; ++pass) {
        PlotAudio a = read_reduced(file, in.info().channels, rate, max_frames,
                                   reduce(static_cast<double>(frames) / rate, rate));
        if (a.total_frames == 0) throw av::Error(path + ": contains no audio samples");
        if (a.total_frames == frames || pass > 0 || path == "-") return a;
        frames = a.total_frames;
    }
}

}  // namespace tfwarp
