#pragma once
// Whole text files in and out, for every text format in av (CSV, JSON, BVH, reports).
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace av {

// The most a side file (time map, markers, groups, jobs) or a motion file may hold: a device
// or a runaway pipe given as one is refused instead of read until memory runs out.
constexpr std::size_t kSideFileMaxBytes = std::size_t{64} << 20;
constexpr std::size_t kMotionFileMaxBytes = std::size_t{2} << 30;

// The file's bytes; throws av::Error "<path>: no such file" and the like, and for a device, a
// socket, or more than `max_bytes`. A pipe is read once, to its end.
std::string read_text_file(const std::string& path, std::size_t max_bytes = kSideFileMaxBytes);

// Writes `text` to `path` atomically (temporary file beside it, renamed); throws av::Error.
void write_text_file(const std::string& path, const std::string& text);

// The same in pieces, for text too large to hold whole (a long motion's rows): nothing is at
// `path` until commit() succeeds; destroyed without a commit (an error on the way), the
// temporary file is removed. Throws av::Error naming `path`.
class TextFileWriter {
public:
    explicit TextFileWriter(const std::string& path);
    ~TextFileWriter();
    TextFileWriter(const TextFileWriter&) = delete;
    TextFileWriter& operator=(const TextFileWriter&) = delete;

    // About `bytes` will be written in all: their disk space is reserved now (AtomicFile::reserve).
    void reserve(unsigned long long bytes);
    void write(std::string_view text);
    void write(const char* first, const char* last) {
        write(std::string_view(first, static_cast<std::size_t>(last - first)));
    }
    void commit();  // flushes, closes and renames onto `path`

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace av
