#include "audio_file_warp.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#ifdef __GLIBC__  // defined by the C++ headers above on glibc
#include <malloc.h>
#endif

#include "av/error.hpp"
#include "progress_bar.hpp"
#include "verbosity.hpp"
#include "warp/stopwatch.hpp"
#include "warp/varispeed.hpp"

namespace tfwarp {
namespace {

// A pass over a file through libsndfile's reader (owned), its read time added to `ms` (the
// stretcher reads on one thread at a time).
class ReaderSource final : public warp::AudioSource {
public:
    ReaderSource(std::unique_ptr<av::AudioReader> reader, double& ms) : reader_(std::move(reader)), ms_(ms) {}
    std::size_t read(float* const* planar, std::size_t frames) override {
        warp::Stopwatch w;
        const std::size_t n = reader_->read(planar, frames);
        ms_ += w.lap_ms();
        return n;
    }

private:
    std::unique_ptr<av::AudioReader> reader_;
    double& ms_;
};

// What a source reads, with the largest |sample| seen.
class PeakSource final : public warp::AudioSource {
public:
    PeakSource(warp::AudioSource& inner, std::size_t channels) : inner_(inner), channels_(channels) {}
    std::size_t read(float* const* planar, std::size_t frames) override {
        const std::size_t n = inner_.read(planar, frames);
        for (std::size_t c = 0; c < channels_; ++c)
            for (std::size_t i = 0; i < n; ++i) peak_ = std::max(peak_, std::abs(planar[c][i]));
        return n;
    }
    float peak() const { return peak_; }

private:
    warp::AudioSource& inner_;
    std::size_t channels_;
    float peak_ = 0.0f;
};

// Each section's output written as it comes, in order; the time and the frames counted, and
// the seconds written shown on the progress bar (of `expected` frames; 0: not known).
class WriterSink final : public warp::AudioSink {
public:
    WriterSink(av::AudioWriter& writer, ProgressBar& bar, double rate, std::size_t expected)
        : writer_(writer), bar_(bar), rate_(rate), expected_(expected) {}
    void write(std::vector<std::vector<float>>& block, std::size_t frames) override {
        warp::Stopwatch w;
        writer_.write(block, 0, frames);
        ms += w.lap_ms();
        written += frames;
        bar_.update(static_cast<double>(written) / rate_, static_cast<double>(expected_) / rate_);
    }
    double ms = 0.0;
    std::size_t written = 0;

private:
    av::AudioWriter& writer_;
    ProgressBar& bar_;
    double rate_;
    std::size_t expected_;
};

}  // namespace

AudioFileInput::AudioFileInput(std::string path, int stream) : path_(std::move(path)) {
    if (stream < 0) {
        try {
            first_reader_ = std::make_unique<av::AudioReader>(path_);
        } catch (const av::Error&) {
            if (path_ == "-") throw;
        }
    }
    if (first_reader_) {
        info_ = first_reader_->info();
        return;
    }
    // FFmpeg (or libsndfile's own error, for a broken .wav/.flac/...).
    decoded_ = av::read_audio_any(path_, stream);
    info_ = av::info_of(*decoded_);
}

std::unique_ptr<warp::AudioSource> AudioFileInput::open_pass() {
    if (decoded_) return std::make_unique<warp::TrackSource>(decoded_->track);
    std::unique_ptr<av::AudioReader> reader;
    if (!passed_) {
        reader = std::move(first_reader_);
    } else if (path_ == "-") {
        throw av::Error("-: standard input can be read only once");
    } else {
        reader = std::make_unique<av::AudioReader>(path_);
    }
    passed_ = true;
    return std::make_unique<ReaderSource>(std::move(reader), read_ms_);
}

float AudioFileInput::for_each_block(const std::function<void(const float* const*, std::size_t)>& block) {
    const std::unique_ptr<warp::AudioSource> pass = open_pass();
    PeakSource source(*pass, info_.channels);
    const std::size_t frames = av::AudioReader::block_frames();
    std::vector<std::vector<float>> buffers(info_.channels, std::vector<float>(frames));
    std::vector<float*> planar(info_.channels);
    for (std::size_t c = 0; c < info_.channels; ++c) planar[c] = buffers[c].data();
    for (;;) {
        const std::size_t n = source.read(planar.data(), frames);
        if (n == 0) break;
        block(planar.data(), n);
    }
    return source.peak();
}

namespace {

// `in` (a fresh pass) through `process(source, sink)` into `output` in the input's sample format:
// the writer, the peak check before the rename, and the counts every audio file command reports.
template <class Process>
AudioFileWarpResult process_audio_file(AudioFileInput& in, const std::string& output,
                                       std::size_t expected_frames, const AudioFileWarpParams& params,
                                       Process process) {
    const av::AudioInfo& info = in.info();
    if (output != "-") av::audio_format_for_path(output, info.format);  // an unwritable format fails first
    av::AudioWriter writer(output, info.format, info.channels, info.rate);
    if (expected_frames > 0) writer.reserve(expected_frames);
    const double read_before = in.read_ms();
    ProgressBarParams bar_params;
    bar_params.enabled = !quiet();
    ProgressBar bar("tfwarp " + (output == "-" ? std::string("stdout") : output), bar_params);
    WriterSink sink(writer, bar, info.rate, expected_frames);
    const std::unique_ptr<warp::AudioSource> pass = in.open_pass();
    AudioFileWarpResult result;
    if (params.before_commit) {
        PeakSource source(*pass, info.channels);
        process(source, sink, result);
        params.before_commit(source.peak());
    } else {
        process(*pass, sink, result);
    }
    if (expected_frames > 0 && sink.written != expected_frames)
        throw av::Error("internal error: " + std::to_string(sink.written) + " frames were produced, not " +
                        std::to_string(expected_frames));
    bar.finish();
    warp::Stopwatch fin;
    result.written = writer.finish();
    result.write_ms = sink.ms + fin.lap_ms();
    result.read_ms = in.read_ms() - read_before;
    result.output_frames = sink.written;
    return result;
}

}  // namespace

AudioFileWarpResult warp_audio_file(AudioFileInput& in, const std::string& output,
                                    const warp::OutputClock& clock, std::size_t expected_frames,
                                    const AudioFileWarpParams& params) {
    const av::AudioInfo& info = in.info();
    warp::SectionParams sections;
    sections.threads = std::max(1u, params.threads);
#ifdef __GLIBC__
    // The workers allocate from the main heap, which main() keeps and backs with huge pages: an
    // arena of their own per thread would fault in and keep a second copy of a section's buffers.
    if (sections.threads > 1) mallopt(M_ARENA_MAX, 1);
#endif
    return process_audio_file(
        in, output, expected_frames, params,
        [&](warp::AudioSource& source, warp::AudioSink& sink, AudioFileWarpResult& result) {
            warp::AudioStretcher stretcher(info.channels, info.rate, clock, params.analysis, sections);
            stretcher.run(source, sink);
            result.input_frames = static_cast<std::size_t>(stretcher.input_frames());
            result.stats = stretcher.stats();
        });
}

AudioFileWarpResult varispeed_audio_file(AudioFileInput& in, const std::string& output,
                                         const warp::TimeMap& map, std::size_t output_frames,
                                         const AudioFileWarpParams& params) {
    const av::AudioInfo& info = in.info();
    return process_audio_file(
        in, output, output_frames, params,
        [&](warp::AudioSource& source, warp::AudioSink& sink, AudioFileWarpResult& result) {
            warp::varispeed(source, info.channels, info.frames, info.rate, map, output_frames, sink);
            result.input_frames = info.frames;
        });
}

}  // namespace tfwarp
