#pragma once
// The length a WAV header declares, read by av itself: libsndfile reads a pipe's data size as
// given and a file's as cut to what the file holds, and does not tell a streaming placeholder
// (a writer that could not seek back: 0xFFFFFFFF from ffmpeg and tfwarp, 0x7ffff000 from sox)
// from a size that lies. One rule for a WAV by path and on standard input: a placeholder is
// read to the end of the stream; any other size must be there at the end, else it is truncated.
#include <cstdint>
#include <string>

namespace av {

struct WavDeclaredSize {
    bool wav = false;          // a RIFF/WAVE header whose data chunk was reached
    bool placeholder = false;  // its data size is a streaming placeholder
    // PCM or float (a frame is one block): the frames the data size declares; 0 otherwise.
    std::uint64_t frames = 0;
};

// From the first bytes of a file; anything not a plain RIFF WAVE (RF64, RIFX, a header longer
// than `head`) is not wav.
WavDeclaredSize wav_declared_size(const std::string& head);

// The first `max_bytes` of the file at `path` (fewer when it is shorter; "" when unreadable).
std::string file_head(const std::string& path, std::size_t max_bytes);

// The first bytes of standard input without consuming them, up to `max_bytes`, as far as the
// header they begin with reaches (a regular file: read in place; a pipe: copied with tee(2),
// up to what the pipe holds). "" for anything else (a terminal, a socket).
std::string standard_input_head(std::size_t max_bytes);

// Enough for a header with the usual chunks before the data (fmt, LIST, fact, bext).
constexpr std::size_t kWavHeadBytes = 64 * 1024;

}  // namespace av
