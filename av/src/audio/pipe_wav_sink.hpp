#pragma once
// A WAV written into a pipe. libsndfile writes a WAV header first and fills in its sizes at the
// end by seeking back, which a pipe cannot do ("this file format does not support pipe write").
// This virtual file lets it seek: the header is held back until the first samples, its sizes
// are filled in from the length announced in advance (or 0xFFFFFFFF, the streaming convention
// sox and ffmpeg read as "until the end"), and the final rewrite of what was already sent is
// dropped.
#include <cstdint>
#include <optional>
#include <string>

#include <sndfile.h>

namespace av {

class PipeWavSink {
public:
    explicit PipeWavSink(int fd) : fd_(fd) {}
    PipeWavSink(const PipeWavSink&) = delete;
    PipeWavSink& operator=(const PipeWavSink&) = delete;

    // The callbacks for sf_open_virtual, with `this` as its user data.
    static SF_VIRTUAL_IO io();
    // Announces the samples to come: `frames` frames of `frame_bytes` bytes each.
    void expect(std::uint64_t frames, std::uint64_t frame_bytes);
    // Sends the held header, its sizes filled in; false when the pipe refuses it. Call before
    // writing the first samples and after sf_close (a no-op once sent).
    bool send_header();
    // False once a write to the pipe failed (a closed reader, a full disk behind it).
    bool ok() const { return ok_; }

    sf_count_t length() const { return end_; }
    sf_count_t seek(sf_count_t offset, int whence);
    sf_count_t write(const void* data, sf_count_t count);
    sf_count_t tell() const { return pos_; }

private:
    bool send(const char* data, std::size_t count);

    int fd_;
    std::string held_;          // the bytes written before the header was sent
    bool header_sent_ = false;  // bytes [0, sent_) went to the pipe
    sf_count_t sent_ = 0, pos_ = 0, end_ = 0;
    std::optional<std::uint64_t> frames_, frame_bytes_;
    bool ok_ = true;
};

}  // namespace av
