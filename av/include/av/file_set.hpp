#pragma once
// Every file one command reads and writes. An output must differ from every input and from
// every other output by identity (device and inode, or the resolved path of a file not made
// yet), never by how it is spelled; and the outputs are committed together, once the command
// has finished all of them, so that a failure in the last leaves the previous files in place.
//
// A FileSet becomes the calling thread's current set for its lifetime. While one is current,
// the readers of av (text, mapped, audio files) add their files as inputs, an AtomicFile adds
// its target as an output, and AtomicFile::commit() only hands its finished temporary over:
// commit() renames them all into place; destroyed without it, the set removes them.
#include <mutex>
#include <string>
#include <vector>

#include <sys/types.h>

namespace av {

struct FileIdentity {
    std::string path;      // as given
    std::string resolved;  // absolute, links resolved (the folder's, for a file not made yet)
    bool exists = false;
    dev_t device = 0;
    ino_t inode = 0;
    bool standard_stream = false;  // "-"
};

FileIdentity identify_file(const std::string& path);
bool same_file(const FileIdentity& a, const FileIdentity& b);

class FileSet {
public:
    // parent: the set of a whole batch, which every job's set is also checked against and
    // recorded in (another thread's; it must outlive this one).
    explicit FileSet(FileSet* parent = nullptr);
    ~FileSet();  // removes staged outputs that were not committed
    FileSet(const FileSet&) = delete;
    FileSet& operator=(const FileSet&) = delete;

    // The calling thread's current set, or nullptr.
    static FileSet* current();

    // Throws av::Error "<output>: is the same file as the input <input>" and the like. A path
    // declared again is fine; two different names of one output within one call are not.
    void declare(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);
    void add_input(const std::string& path);
    // For AtomicFile: the output about to be written; a second writer of one file is refused.
    void claim_output(const std::string& path);
    // For AtomicFile::commit(): the finished temporary, renamed onto `target` by commit().
    void stage(const std::string& temp, const std::string& target);

    // Renames every staged output onto its target, in the order they were finished.
    void commit();
    // Where a finished output can be read back before commit(): its staged temporary, or
    // `target` itself when it is not staged here.
    std::string finished_path(const std::string& target) const;

private:
    struct Output {
        FileIdentity id;
        bool claimed = false;
    };
    struct Staged {
        std::string temp, target;
    };
    void check_input_locked(const FileIdentity& in) const;
    void check_output_locked(const FileIdentity& out) const;
    const Output* find_output_locked(const FileIdentity& id) const;
    // A job's output in its batch's set: refused when another job (or the batch) has it.
    void add_job_output(const FileIdentity& id);

    FileSet* parent_;
    FileSet* previous_;
    mutable std::mutex mutex_;
    std::vector<FileIdentity> inputs_;
    std::vector<Output> outputs_;
    std::vector<Staged> staged_;
};

// The readers' hook: `path` added as an input of the current set, if there is one.
void note_input(const std::string& path);

// declare() on the current set; without one, the same checks on a set made for the call.
void declare_files(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

// finished_path() of the current set (`target` without one).
std::string finished_output_path(const std::string& target);

// Commits what the current set has staged so far (a report written before a refusal).
void commit_staged_outputs();

}  // namespace av
