#pragma once
// A file's bytes read in place: a regular file is mapped read-only, so a 150 MB motion is
// neither copied out of the page cache nor laid into fresh zero-filled memory first (on this
// project's 2-core machine that copy and its page faults took 0.3-0.4 s of a 100k-frame BVH's
// read). Pipes and other files that cannot be mapped are read whole as read_text_file does.
#include <string>
#include <string_view>

namespace av {

class MappedTextFile {
public:
    // Throws av::Error as read_text_file does ("<path>: no such file" and the like).
    explicit MappedTextFile(const std::string& path);
    ~MappedTextFile();
    MappedTextFile(const MappedTextFile&) = delete;
    MappedTextFile& operator=(const MappedTextFile&) = delete;

    // Valid while this object lives. A file truncated by another process while mapped raises
    // SIGBUS, which the handler of install_interrupt_cleanup() turns into a one-line error
    // (exit 2) after removing the temporaries; that is the price of not copying it.
    std::string_view text() const { return text_; }

private:
    void* map_ = nullptr;
    std::size_t map_size_ = 0;
    std::string copy_;  // the bytes when the file could not be mapped
    std::string_view text_;
};

}  // namespace av
