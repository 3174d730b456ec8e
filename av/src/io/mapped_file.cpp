#include "av/mapped_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/text_file.hpp"

namespace av {

MappedTextFile::MappedTextFile(const std::string& path) {
    note_input(path);
    struct stat st {};
    // Only a regular file is opened here: a named pipe would block the open.
    const int fd = ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)
                       ? ::open(path.c_str(), O_RDONLY | O_CLOEXEC)
                       : -1;
    if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        if (static_cast<unsigned long long>(st.st_size) > kMotionFileMaxBytes) {
            ::close(fd);
            throw Error(path + ": larger than " + std::to_string(kMotionFileMaxBytes >> 20) +
                        " MiB, more than this input may be");
        }
        // MAP_POPULATE: the page tables are filled in this one call, not by a fault per 64 KB
        // while the rows are parsed on two threads.
        void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE,
                         fd, 0);
        if (p != MAP_FAILED) {
            map_ = p;
            map_size_ = static_cast<std::size_t>(st.st_size);
            text_ = std::string_view(static_cast<const char*>(p), map_size_);
        }
    }
    if (fd >= 0) ::close(fd);
    if (map_) return;
    // Not mappable (a pipe, an empty or missing file, a directory): read_text_file reads it or
    // throws the error every reader reports.
    copy_ = read_text_file(path, kMotionFileMaxBytes);
    text_ = copy_;
}

MappedTextFile::~MappedTextFile() {
    if (map_) ::munmap(map_, map_size_);
}

}  // namespace av
