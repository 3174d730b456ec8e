#pragma once
// Audio files block by block (WAV, FLAC, OGG, AIFF through libsndfile), for programs that stream
// a file through StreamStretcher. Integer PCM comes in as float exactly and is written back at
// its own depth, so an unchanged file passes through bit for bit.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "tfwarp/export.hpp"

namespace tfwarp {

struct AudioFileInfo {
    std::size_t frames = 0;  // 0: not known in advance (standard input)
    double rate = 0.0;
    std::size_t channels = 0;
    std::string format_name;  // e.g. "WAV, 16-bit PCM"
    int format_code = 0;      // container and sample type, to write another file the same way
};

class TFWARP_API AudioFileReader {
public:
    // "-" reads a WAV from standard input. Throws FileError naming the file.
    explicit AudioFileReader(const std::string& path);
    ~AudioFileReader();
    AudioFileReader(const AudioFileReader&) = delete;
    AudioFileReader& operator=(const AudioFileReader&) = delete;

    const AudioFileInfo& info() const;
    // Appends up to max_frames frames to block[c] (resized to the channel count); returns how
    // many, 0 at the end.
    std::size_t read(std::vector<std::vector<float>>& block, std::size_t max_frames);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

class TFWARP_API AudioFileWriter {
public:
    // The container follows the extension; format_code (from AudioFileInfo) keeps a source's
    // sample type where the container can hold it (0: 16-bit PCM). Written to a temporary file
    // renamed by finish(): destroyed unfinished, it leaves nothing.
    AudioFileWriter(const std::string& path, std::size_t channels, double rate, int format_code = 0);
    ~AudioFileWriter();
    AudioFileWriter(const AudioFileWriter&) = delete;
    AudioFileWriter& operator=(const AudioFileWriter&) = delete;

    // Writes frames [begin, begin + frames) of every block[c].
    void write(const std::vector<std::vector<float>>& block, std::size_t begin, std::size_t frames);
    // Returns the number of samples clipped to the format's range.
    std::size_t finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tfwarp
