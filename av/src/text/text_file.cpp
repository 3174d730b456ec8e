#include "av/text_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"

namespace av {
namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using FileHandle = std::unique_ptr<std::FILE, FileCloser>;

struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
};

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
    note_input(path);
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) {
        const int err = errno;
        throw Error(path + ": " + (err == ENOENT ? std::string("no such file") : std::strerror(err)));
    }
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory");
    // A device (/dev/zero, a terminal) or socket has no end to read to.
    if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
        throw Error(path + ": not a regular file (a device or a socket)");
    const std::string too_large =
        path + ": larger than " + std::to_string(max_bytes >> 20) + " MiB, more than this input may be";
    if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > max_bytes)
        throw Error(too_large);
    // Non-blocking open: a named pipe whose writer has gone reads as empty instead of waiting
    // for a writer that never comes. The reads themselves block as usual.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        const int err = errno;
        throw Error(path + ": cannot open: " + std::strerror(err));
    }
    const FdCloser closer{fd};
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    std::string text;
    // A regular file is read in one piece into a string of its size (no regrowth and copies
    // of a 150 MB motion file); pipes and files that change size keep reading in blocks.
    std::size_t have = 0;
    if (S_ISREG(st.st_mode) && st.st_size > 0) text.resize(static_cast<std::size_t>(st.st_size));
    for (;;) {
        if (have == text.size()) {
            if (have >= max_bytes + 1) throw Error(too_large);
            text.resize(std::min(max_bytes + 1, std::max<std::size_t>(have * 2, 65536)));
        }
        const ssize_t got = ::read(fd, &text[have], text.size() - have);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) throw Error(path + ": read error: " + std::strerror(errno));
        if (got == 0) break;
        have += static_cast<std::size_t>(got);
    }
    if (have > max_bytes) throw Error(too_large);
    text.resize(have);
    return text;
}

struct TextFileWriter::Impl {
    std::string path;
    AtomicFile temp;
    FileHandle file;
    explicit Impl(const std::string& p) : path(p), temp(p) {}
};

TextFileWriter::TextFileWriter(const std::string& path) : impl_(std::make_unique<Impl>(path)) {
    impl_->file.reset(std::fopen(impl_->temp.temp_path().c_str(), "wb"));
    if (!impl_->file) {
        const int err = errno;
        throw Error(path + ": cannot open for writing: " + std::strerror(err));
    }
}

TextFileWriter::~TextFileWriter() = default;

void TextFileWriter::reserve(unsigned long long bytes) { impl_->temp.reserve(bytes); }

void TextFileWriter::write(std::string_view text) {
    if (!impl_->file) throw Error(impl_->path + ": write after commit");
    errno = 0;
    if (std::fwrite(text.data(), 1, text.size(), impl_->file.get()) != text.size()) {
        const int err = errno;
        throw Error(impl_->path + ": write failed: " + (err ? std::strerror(err) : "short write"));
    }
}

void TextFileWriter::commit() {
    if (!impl_->file) throw Error(impl_->path + ": committed twice");
    // fclose flushes the buffer: a full disk often shows only here.
    if (std::fclose(impl_->file.release()) != 0) {
        const int err = errno;
        throw Error(impl_->path + ": write failed: " + std::strerror(err));
    }
    impl_->temp.commit();
}

void write_text_file(const std::string& path, const std::string& text) {
    TextFileWriter out(path);
    out.reserve(text.size());
    out.write(text);
    out.commit();
}

}  // namespace av
