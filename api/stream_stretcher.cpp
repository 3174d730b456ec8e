#include "tfwarp/stream_stretcher.hpp"

#include <cmath>
#include <string>

#include "facade.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/stretch_limits.hpp"

namespace tfwarp {
namespace {

void check_stream(std::size_t channels, double rate) {
    if (channels == 0) throw Error("the stream has no channels");
    if (!(std::isfinite(rate) && rate > 0)) throw Error("the rate must be a finite number > 0");
}

warp::AudioAnalysisParams analysis_of(const StretchOptions& options) {
    warp::AudioAnalysisParams analysis;
    analysis.fixed_window = options.window;
    return analysis;
}

warp::SectionParams sections_of(const StretchOptions& options) {
    warp::SectionParams sections;
    sections.threads = options.threads > 0 ? options.threads : 1;
    return sections;
}

}  // namespace

struct StreamStretcher::Impl {
    std::size_t channels;
    double rate;
    std::size_t output_length;
    warp::AudioStretcher stretcher;
};

StreamStretcher::StreamStretcher(std::size_t channels, double rate, double factor,
                                 const StretchOptions& options) {
    translate_errors([&] {
        check_stream(channels, rate);
        warp::check_stretch_request(spec_of(StretchTarget::by_factor(factor), options.window));
        warp::check_audio_factor(factor);
        warp::check_audio_window(static_cast<long long>(options.window), 0);
        impl_.reset(new Impl{channels, rate, 0,
                             warp::AudioStretcher(channels, rate, warp::OutputClock::from_factor(factor),
                                                  analysis_of(options), sections_of(options))});
    });
}

StreamStretcher::StreamStretcher(std::size_t channels, double rate, std::size_t input_frames,
                                 const StretchTarget& target, const StretchOptions& options) {
    translate_errors([&] {
        check_stream(channels, rate);
        warp::check_stretch_request(spec_of(target, options.window));
        if (input_frames == 0) throw Error("the stream has no samples");
        const warp::StretchTarget resolved = resolve_audio_target(target, input_frames, rate, options.window);
        const warp::OutputClock clock =
            warp::OutputClock::from_map(resolved.map, rate, input_frames, resolved.output_frames);
        impl_.reset(new Impl{
            channels, rate, resolved.output_frames,
            warp::AudioStretcher(channels, rate, clock, analysis_of(options), sections_of(options))});
    });
}

StreamStretcher::~StreamStretcher() = default;

void StreamStretcher::push(const float* const* planar, std::size_t frames) {
    translate_errors([&] { impl_->stretcher.push(planar, frames); });
}

void StreamStretcher::finish() {
    translate_errors([&] { impl_->stretcher.finish(); });
}

std::size_t StreamStretcher::pull(std::vector<std::vector<float>>& out) {
    return translate_errors([&] { return impl_->stretcher.pull(out); });
}

std::size_t StreamStretcher::channels() const { return impl_->channels; }
double StreamStretcher::rate() const { return impl_->rate; }
std::size_t StreamStretcher::output_length() const { return impl_->output_length; }
long long StreamStretcher::input_frames() const { return impl_->stretcher.input_frames(); }
long long StreamStretcher::output_frames() const { return impl_->stretcher.output_frames(); }

}  // namespace tfwarp
