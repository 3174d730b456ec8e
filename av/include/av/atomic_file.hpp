#pragma once
// Never a partial or clobbered output: write to a temporary file in the target's folder, then
// rename over the target on success. A run that fails or is interrupted (any signal that ends
// the process and can be caught) removes its temporary file; one killed outright leaves it for
// the next run in that folder to remove. Under a FileSet (av/file_set.hpp) commit() hands the
// finished file to the set, which renames all of a command's outputs together.
#include <string>

namespace av {
class FileSet;
}

namespace av {

// Throws av::Error when `output` is the same file as `input` (also through links), or its
// folder does not exist or is not writable.
void check_output_path(const std::string& input, const std::string& output);

class AtomicFile {
public:
    explicit AtomicFile(const std::string& target);  // creates the temporary file; throws av::Error
    ~AtomicFile();                                   // removes the temporary unless committed
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& temp_path() const { return temp_; }
    const std::string& target() const { return target_; }
    // A hint that about `bytes` will be written: the disk space is allocated now, in one call,
    // instead of page by page as the writes arrive (on ext4 a third less system time for the
    // writes, and less for the machine's writeback too). The file's size does not change. A
    // reservation larger than what was written is given back by commit(); one the file system
    // refuses, or more than half its free space, is not made (a full disk then fails the
    // writes, as without it).
    void reserve(unsigned long long bytes);
    // Rename onto the target, without fsync (or, under a FileSet, staged for the set's
    // commit); throws av::Error on failure.
    void commit();

private:
    std::string target_, temp_;
    FileSet* set_ = nullptr;  // the thread's set when made: commit() stages into it
    unsigned long long reserved_ = 0;
    bool committed_ = false;
};

// Installs handlers for every catchable signal that ends the process (SIGHUP, SIGINT, SIGQUIT,
// SIGTERM, SIGPIPE, ...) that remove every live temporary file and exit non-zero (128 + signal;
// SIGBUS, an input truncated while mapped, says so and exits 2), and ignores SIGXFSZ so that a file-size
// limit fails the write (EFBIG) and goes through the ordinary error path instead of killing the process
// mid-file.
void install_interrupt_cleanup();

}  // namespace av
