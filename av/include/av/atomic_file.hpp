#pragma once
// Never a partial or clobbered output: write to a temporary file in the target's folder, then
// rename over the target on success. A run that fails or is interrupted (SIGINT, SIGTERM)
// removes its temporary file.
#include <string>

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
    // Rename onto the target, without fsync; throws av::Error on failure.
    void commit();

private:
    std::string target_, temp_;
    unsigned long long reserved_ = 0;
    bool committed_ = false;
};

// Installs SIGINT/SIGTERM handlers that remove every live temporary file and exit non-zero
// (128 + signal), and ignores SIGXFSZ so that a file-size limit fails the write (EFBIG) and
// goes through the ordinary error path instead of killing the process mid-file.
void install_interrupt_cleanup();

}  // namespace av
