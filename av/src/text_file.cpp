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
    char buf[65536];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, file.get())) > 0) text.append(buf, got);
    if (std::ferror(file.get())) throw Error(path + ": read error");
    return text;
}

void write_text_file(const std::string& path, const std::string& text) {
    AtomicFile temp(path);
    {
        FileHandle file(std::fopen(temp.temp_path().c_str(), "wb"));
        if (!file) {
            const int err = errno;
            throw Error(path + ": cannot open for writing: " + std::strerror(err));
        }
        errno = 0;
        if (std::fwrite(text.data(), 1, text.size(), file.get()) != text.size()) {
            const int err = errno;
            throw Error(path + ": write failed: " + (err ? std::strerror(err) : "short write"));
        }
        // fclose flushes the buffer: a full disk often shows only here.
        if (std::fclose(file.release()) != 0) {
            const int err = errno;
            throw Error(path + ": write failed: " + std::strerror(err));
        }
    }
    temp.commit();
}

}  // namespace av
