#include "audio/pipe_wav_sink.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <unistd.h>

namespace av {
namespace {

PipeWavSink& sink(void* user) { return *static_cast<PipeWavSink*>(user); }

void put_u32(std::string& bytes, std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes[at + k] = static_cast<char>((v >> (8 * k)) & 0xFF);
}

std::uint32_t get_u32(const std::string& bytes, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
}

// A size field: the exact count when it fits, else 0xFFFFFFFF ("unknown, read to the end").
std::uint32_t size_field(std::optional<std::uint64_t> bytes) {
    return bytes && *bytes < 0xFFFFFFFFull ? static_cast<std::uint32_t>(*bytes) : 0xFFFFFFFFu;
}

}  // namespace

SF_VIRTUAL_IO PipeWavSink::io() {
    SF_VIRTUAL_IO v{};
    v.get_filelen = [](void* u) { return sink(u).length(); };
    v.seek = [](sf_count_t offset, int whence, void* u) { return sink(u).seek(offset, whence); };
    v.read = [](void*, sf_count_t, void*) -> sf_count_t { return 0; };
    v.write = [](const void* p, sf_count_t n, void* u) { return sink(u).write(p, n); };
    v.tell = [](void* u) { return sink(u).tell(); };
    return v;
}

void PipeWavSink::expect(std::uint64_t frames, std::uint64_t frame_bytes) {
    frames_ = frames;
    frame_bytes_ = frame_bytes;
}

sf_count_t PipeWavSink::seek(sf_count_t offset, int whence) {
    const sf_count_t base = whence == SEEK_CUR ? pos_ : whence == SEEK_END ? end_ : 0;
    if (base + offset < 0) return -1;
    pos_ = base + offset;
    return pos_;
}

sf_count_t PipeWavSink::write(const void* data, sf_count_t count) {
    const char* p = static_cast<const char*>(data);
    if (!header_sent_) {
        const auto at = static_cast<std::size_t>(pos_);
        if (held_.size() < at + static_cast<std::size_t>(count))
            held_.resize(at + static_cast<std::size_t>(count));
        std::memcpy(&held_[at], p, static_cast<std::size_t>(count));
    } else {
        // What lies before sent_ is the header's final rewrite: the pipe already has its bytes.
        const sf_count_t skip = std::clamp<sf_count_t>(sent_ - pos_, 0, count);
        if (pos_ + skip > sent_) ok_ = false;  // a gap: the pipe cannot skip ahead
        if (ok_ && count > skip && send(p + skip, static_cast<std::size_t>(count - skip)))
            sent_ += count - skip;
    }
    pos_ += count;
    end_ = std::max(end_, pos_);
    return count;
}

bool PipeWavSink::send_header() {
    if (header_sent_) return ok_;
    header_sent_ = true;
    // RIFF size at 4; then chunks of id, size, body: fact holds the frame count, data the samples.
    const std::optional<std::uint64_t> data_bytes =
        frames_ && frame_bytes_ ? std::optional<std::uint64_t>(*frames_ * *frame_bytes_) : std::nullopt;
    std::size_t at = 12;
    while (held_.size() >= 12 && at + 8 <= held_.size()) {
        const std::string id = held_.substr(at, 4);
        if (id == "fact" && frames_ && at + 12 <= held_.size()) put_u32(held_, at + 8, size_field(frames_));
        if (id == "data") {
            put_u32(held_, at + 4, size_field(data_bytes));
            const std::optional<std::uint64_t> riff =
                data_bytes ? std::optional<std::uint64_t>(at + *data_bytes + (*data_bytes & 1))
                           : std::nullopt;
            put_u32(held_, 4, size_field(riff));
            break;
        }
        at += 8 + get_u32(held_, at + 4);
    }
    if (ok_ && send(held_.data(), held_.size())) sent_ = static_cast<sf_count_t>(held_.size());
    held_.clear();
    return ok_;
}

bool PipeWavSink::send(const char* data, std::size_t count) {
    while (count > 0) {
        const ssize_t n = ::write(fd_, data, count);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return ok_ = false;
        data += n;
        count -= static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace av
