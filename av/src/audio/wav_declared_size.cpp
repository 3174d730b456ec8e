#include "audio/wav_declared_size.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

namespace av {
namespace {

std::uint32_t le32(const std::string& s, std::size_t at) {
    const auto* p = reinterpret_cast<const unsigned char*>(s.data() + at);
    return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

std::uint16_t le16(const std::string& s, std::size_t at) {
    const auto* p = reinterpret_cast<const unsigned char*>(s.data() + at);
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

constexpr std::uint32_t kFfmpegPlaceholder = 0xFFFFFFFFu, kSoxPlaceholder = 0x7ffff000u;
constexpr std::uint16_t kPcm = 1, kFloat = 3, kExtensible = 0xFFFE;

// The header up to the data chunk's size field is all in `head`: a pipe's copy can stop there.
bool header_complete(const std::string& head) {
    if (head.size() < 12) return false;
    if (head.compare(0, 4, "RIFF") != 0 || head.compare(8, 4, "WAVE") != 0) return true;
    for (std::size_t at = 12; at + 8 <= head.size();) {
        if (head.compare(at, 4, "data") == 0) return true;
        at += 8 + ((static_cast<std::size_t>(le32(head, at + 4)) + 1) & ~std::size_t{1});
    }
    return false;
}

void pause_a_millisecond() {
    const timespec t{0, 1000000};
    nanosleep(&t, nullptr);
}

// What the pipe on standard input holds, up to max_bytes, without taking it: tee(2) copies
// from the start of the pipe each time, so the copy grows as the writer adds bytes, until the
// header is complete, the writer has closed, or the pipe is full.
std::string pipe_head(std::size_t max_bytes) {
    int copy[2];
    if (pipe2(copy, O_CLOEXEC | O_NONBLOCK) != 0) return "";
    std::string head;
    std::string buffer(max_bytes, '\0');
    for (;;) {
        pollfd p{STDIN_FILENO, POLLIN, 0};
        if (poll(&p, 1, -1) < 0 && errno != EINTR) break;
        const bool closed = (p.revents & (POLLHUP | POLLERR)) != 0;
        const ssize_t n = tee(STDIN_FILENO, copy[1], max_bytes, SPLICE_F_NONBLOCK);
        if (n < 0 && errno != EAGAIN) break;
        if (n > 0) {
            head.clear();
            for (ssize_t left = n; left > 0;) {
                const ssize_t r = read(copy[0], &buffer[0], static_cast<std::size_t>(left));
                if (r <= 0) break;
                head.append(buffer.data(), static_cast<std::size_t>(r));
                left -= r;
            }
        }
        if (closed || header_complete(head) || head.size() >= max_bytes) break;
        // As much as the pipe holds and still no data chunk: the rest cannot be seen.
        if (n > 0 && fcntl(STDIN_FILENO, F_GETPIPE_SZ) <= n) break;
        pause_a_millisecond();
    }
    close(copy[0]);
    close(copy[1]);
    return head;
}

}  // namespace

WavDeclaredSize wav_declared_size(const std::string& head) {
    WavDeclaredSize d;
    if (head.size() < 12 || head.compare(0, 4, "RIFF") != 0 || head.compare(8, 4, "WAVE") != 0) return d;
    std::uint16_t tag = 0, block = 0;
    for (std::size_t at = 12; at + 8 <= head.size();) {
        const std::uint32_t size = le32(head, at + 4);
        if (head.compare(at, 4, "fmt ") == 0 && at + 8 + 14 <= head.size()) {
            tag = le16(head, at + 8);
            block = le16(head, at + 8 + 12);
        }
        if (head.compare(at, 4, "data") == 0) {
            d.wav = true;
            d.placeholder = size == kFfmpegPlaceholder || size == kSoxPlaceholder;
            if (!d.placeholder && block > 0 && (tag == kPcm || tag == kFloat || tag == kExtensible))
                d.frames = size / block;
            return d;
        }
        at += 8 + ((static_cast<std::size_t>(size) + 1) & ~std::size_t{1});
    }
    return d;
}

std::string file_head(const std::string& path, std::size_t max_bytes) {
    const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return "";
    std::string head(max_bytes, '\0');
    struct stat st {};
    ssize_t n = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) ? pread(fd, &head[0], max_bytes, 0) : 0;
    close(fd);
    head.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return head;
}

std::string standard_input_head(std::size_t max_bytes) {
    struct stat st {};
    if (fstat(STDIN_FILENO, &st) != 0) return "";
    if (S_ISFIFO(st.st_mode)) return pipe_head(max_bytes);
    if (!S_ISREG(st.st_mode)) return "";
    const off_t at = lseek(STDIN_FILENO, 0, SEEK_CUR);
    if (at < 0) return "";
    std::string head(max_bytes, '\0');
    const ssize_t n = pread(STDIN_FILENO, &head[0], max_bytes, at);
    head.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return head;
}

}  // namespace av
