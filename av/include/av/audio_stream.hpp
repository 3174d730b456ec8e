#pragma once
// Audio files block by block, for streams longer than memory: integer PCM read as int32 / 2^31,
// written rounded at its own depth, so 8-, 16- and 24-bit samples pass through bit for bit;
// "-" is standard input and output (WAV). read_audio_file / write_audio_file are these two
// run over a whole file, so the sample conversion exists once.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "av/audio_file.hpp"

namespace av {

class AudioReader {
public:
    // "-" reads standard input. Throws av::Error("<path>: <problem>").
    explicit AudioReader(const std::string& path);
    // A file's bytes in memory (`size` bytes at `data`, not copied: they must outlive the
    // reader); errors name `name`.
    AudioReader(const void* data, std::size_t size, const std::string& name);
    ~AudioReader();
    AudioReader(const AudioReader&) = delete;
    AudioReader& operator=(const AudioReader&) = delete;

    // frames is 0 when the length is not known in advance (a pipe).
    const AudioInfo& info() const;
    // Appends up to max_frames frames to planar[c] (resized to the channel count); returns how
    // many, 0 at the end. At the end it checks the data was complete (throws when truncated).
    std::size_t read(std::vector<std::vector<float>>& planar, std::size_t max_frames);
    // The same into planar[c][0 .. max_frames) for each channel c (the caller's buffers, reused
    // from block to block without a zero fill); reads at most block_frames() at a time.
    std::size_t read(float* const* planar, std::size_t max_frames);
    static std::size_t block_frames();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

class AudioWriter {
public:
    // `format` is resolved with audio_format_for_path (for "-": WAV). A file is written to a
    // temporary beside it and renamed by finish(); destroyed unfinished, it leaves nothing.
    AudioWriter(const std::string& path, const AudioFormat& format, std::size_t channels, double rate);
    ~AudioWriter();
    AudioWriter(const AudioWriter&) = delete;
    AudioWriter& operator=(const AudioWriter&) = delete;

    // A hint that about `frames` frames will be written: for fixed-size samples (PCM, float)
    // their disk space is reserved now (AtomicFile::reserve). For "-" into a pipe, the WAV
    // header announces exactly this length (without the call: 0xFFFFFFFF, "to the end").
    // Ignored for compressed formats.
    void reserve(std::size_t frames);
    // Writes frames [begin, begin + frames) of every planar[c].
    void write(const std::vector<std::vector<float>>& planar, std::size_t begin, std::size_t frames);
    AudioWriteResult finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace av
