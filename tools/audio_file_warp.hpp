#pragma once
// An audio file warped into another block by block, as `stretch`, `sync` and `align` all do it:
// the thread that warps a section reads it and writes its output (warp::AudioStretcher::run), so
// memory stays about a section and a half per thread whatever the file's length; varispeed
// (`sync --method resample`) streams through the same reader and writer. Files that libsndfile
// cannot stream (MP4, MKV, a chosen --stream) are decoded whole by FFmpeg once and go through
// the same path.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "av/audio_file.hpp"
#include "av/audio_input.hpp"
#include "av/audio_stream.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/time_map.hpp"

namespace tfwarp {

// An audio input opened for one or more passes over its samples (movable, but not while a
// pass it opened is still being read: the pass counts its time into it).
class AudioFileInput {
public:
    // stream -1: the file's audio; N: stream N of a container (decoded by FFmpeg). "-" is a WAV
    // on standard input (one pass only). Throws av::Error "<path>: ...".
    explicit AudioFileInput(std::string path, int stream = -1);
    // frames is 0 when the length is not known in advance (a pipe).
    const av::AudioInfo& info() const { return info_; }
    const std::string& path() const { return path_; }
    // A source reading the samples from the first frame: a new pass each call (the file is
    // opened again; a pipe cannot be, and throws on a second pass).
    std::unique_ptr<warp::AudioSource> open_pass();
    // Calls `block(planar, frames)` over the whole input in blocks, in order (a pass); returns
    // the largest |sample| it read.
    float for_each_block(const std::function<void(const float* const* planar, std::size_t frames)>& block);
    // Milliseconds spent reading so far, over every pass and thread.
    double read_ms() const { return read_ms_; }

private:
    std::string path_;
    av::AudioInfo info_;
    std::unique_ptr<av::AudioReader> first_reader_;  // the first pass's, opened to read the header
    std::optional<av::AudioInput> decoded_;          // what FFmpeg decoded, when libsndfile cannot stream it
    bool passed_ = false;
    double read_ms_ = 0.0;  // time in reads, over every pass
};

struct AudioFileWarpParams {
    warp::AudioAnalysisParams analysis;
    unsigned threads = 1;
    // Called after every sample is written and before the output is renamed into place, with
    // the largest |sample| of the input: a throw leaves no output (sync refuses silence so).
    std::function<void(float input_peak)> before_commit;
};

struct AudioFileWarpResult {
    std::size_t input_frames = 0;
    std::size_t output_frames = 0;
    warp::StretchStats stats;
    av::AudioWriteResult written;
    double read_ms = 0.0;   // summed over the threads that read
    double write_ms = 0.0;  // the same, with the final flush and rename
};

// `in` (a fresh pass) warped by `clock` into `output` ("-": standard output), in the input's
// sample format. `expected_frames` (0: unknown) reserves the output's disk space and is checked
// against what the warp produced.
AudioFileWarpResult warp_audio_file(AudioFileInput& in, const std::string& output,
                                    const warp::OutputClock& clock, std::size_t expected_frames,
                                    const AudioFileWarpParams& params = {});

// `in` (a fresh pass) played at the speed of `map` (input -> output seconds), the pitch following
// (warp::varispeed), into exactly `output_frames` frames of `output`; params.analysis and
// params.threads do not apply.
AudioFileWarpResult varispeed_audio_file(AudioFileInput& in, const std::string& output,
                                         const warp::TimeMap& map, std::size_t output_frames,
                                         const AudioFileWarpParams& params = {});

}  // namespace tfwarp
