#include "av/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include <sys/stat.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"

namespace av {
namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using FileHandle = std::unique_ptr<std::FILE, FileCloser>;

}  // namespace

std::string read_text_file(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) {
        const int err = errno;
        throw Error(path + ": " + (err == ENOENT ? std::string("no such file") : std::strerror(err)));
    }
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory");
    FileHandle file(std::fopen(path.c_str(), "rb"));
    if (!file) {
        const int err = errno;
        throw Error(path + ": cannot open: " + std::strerror(err));
    }
    std::string text;
    // A regular file is read in one piece into a string of its size (no regrowth and copies
    // of a 150 MB motion file); pipes and files that change size keep reading in blocks.
    if (S_ISREG(st.st_mode) && st.st_size > 0) {
        text.resize(static_cast<std::size_t>(st.st_size));
        text.resize(std::fread(&text[0], 1, text.size(), file.get()));
    }
    char buf[65536];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, file.get())) > 0) text.append(buf, got);
    if (std::ferror(file.get())) throw Error(path + ": read error");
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
