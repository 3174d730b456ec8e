#include "av/atomic_file.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "av/error.hpp"

namespace av {
namespace {

std::string errno_text(int err) { return std::strerror(err); }

// The folder a path lives in and its last component, without touching the file system.
void split_path(const std::string& path, std::string& folder, std::string& name) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) {
        folder = ".";
        name = path;
    } else {
        folder = slash == 0 ? "/" : path.substr(0, slash);
        name = path.substr(slash + 1);
    }
}

// The registry of live temporary files that the SIGINT/SIGTERM handler removes. A signal
// handler can only touch lock-free atomics and fixed storage, so this is the one piece of
// process-wide mutable state in av: a fixed table of path buffers, each guarded by a state
// word (free -> claimed while being written -> live). Signals are blocked around every change,
// so the handler never sees a half-written entry of its own thread.
constexpr int kSlotFree = 0, kSlotClaimed = 1, kSlotLive = 2;
constexpr std::size_t kSlots = 64;

struct Slot {
    std::atomic<int> state{kSlotFree};
    // Initialised (to zeros) so that g_slots is constant-initialised: left out, the table got a
    // start-up constructor that wrote every slot's state, faulting in its 64 pages (260 KB) in
    // every run, even `tfwarp --help`.
    char path[PATH_MAX] = {};
};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs lock-free atomics");

Slot g_slots[kSlots];

// Blocks SIGINT and SIGTERM for its lifetime, so a registry change and the file-system call it
// describes happen together as far as the handler is concerned.
class SignalBlock {
public:
    SignalBlock() {
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, SIGINT);
        sigaddset(&set, SIGTERM);
        pthread_sigmask(SIG_BLOCK, &set, &old_);
    }
    ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
    SignalBlock(const SignalBlock&) = delete;
    SignalBlock& operator=(const SignalBlock&) = delete;

private:
    sigset_t old_;
};

// Returns the slot index, or -1 when the table is full (the file is then still removed by the
// destructor, only not on a signal).
int register_temp(const std::string& path) {
    if (path.size() >= PATH_MAX) return -1;
    for (std::size_t i = 0; i < kSlots; ++i) {
        int expected = kSlotFree;
        if (g_slots[i].state.compare_exchange_strong(expected, kSlotClaimed)) {
            std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
            g_slots[i].state.store(kSlotLive);
            return static_cast<int>(i);
        }
    }
    return -1;
}

void unregister_temp(const std::string& path) {
    for (std::size_t i = 0; i < kSlots; ++i) {
        if (g_slots[i].state.load() == kSlotLive && path == g_slots[i].path) {
            g_slots[i].state.store(kSlotFree);
            return;
        }
    }
}

extern "C" void remove_temps_and_exit(int sig) {
    for (std::size_t i = 0; i < kSlots; ++i)
        if (g_slots[i].state.load() == kSlotLive) unlink(g_slots[i].path);
    _exit(128 + sig);  // 130 for SIGINT, 143 for SIGTERM, as a shell reports them
}

}  // namespace

void check_output_path(const std::string& input, const std::string& output) {
    if (output.empty()) throw Error("output path is empty");
    if (output.back() == '/') throw Error(output + ": is a directory");

    struct stat out_st {};
    const bool out_exists = stat(output.c_str(), &out_st) == 0;
    if (out_exists && S_ISDIR(out_st.st_mode)) throw Error(output + ": is a directory");

    // Same inode catches hard links and symlinks to the input; realpath catches the rest
    // (e.g. a path through a symlinked folder) when both exist.
    struct stat in_st {};
    if (out_exists && !input.empty() && stat(input.c_str(), &in_st) == 0) {
        if (in_st.st_dev == out_st.st_dev && in_st.st_ino == out_st.st_ino)
            throw Error(output + ": is the same file as the input " + input);
    }
    if (!input.empty()) {
        char in_real[PATH_MAX], out_real[PATH_MAX];
        if (realpath(input.c_str(), in_real) && realpath(output.c_str(), out_real) &&
            std::strcmp(in_real, out_real) == 0)
            throw Error(output + ": is the same file as the input " + input);
    }

    std::string folder, name;
    split_path(output, folder, name);
    if (name.empty() || name == "." || name == "..") throw Error(output + ": is a directory");
    struct stat dir_st {};
    if (stat(folder.c_str(), &dir_st) != 0)
        throw Error(output + ": output folder " + folder + " does not exist");
    if (!S_ISDIR(dir_st.st_mode)) throw Error(output + ": " + folder + " is not a folder");
    if (access(folder.c_str(), W_OK | X_OK) != 0)
        throw Error(output + ": output folder " + folder + " is not writable");
}

AtomicFile::AtomicFile(const std::string& target) : target_(target) {
    std::string folder, name;
    split_path(target, folder, name);
    if (name.empty()) throw Error(target + ": is a directory");
    std::string pattern = folder + "/." + name + ".tmp-XXXXXX";

    // The output gets the target's permissions when it replaces a file, otherwise the usual
    // 0666 & ~umask (mkstemp creates 0600).
    mode_t mode;
    struct stat st {};
    if (stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
        mode = st.st_mode & 07777;
    } else {
        const mode_t mask = umask(0);
        umask(mask);
        mode = 0666 & ~mask;
    }

    SignalBlock block;
    const int fd = mkstemp(&pattern[0]);
    if (fd < 0) {
        const int err = errno;
        throw Error(target + ": cannot create a temporary file in " + folder + ": " + errno_text(err));
    }
    register_temp(pattern);
    temp_ = pattern;
    fchmod(fd, mode);
    close(fd);
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    SignalBlock block;
    unlink(temp_.c_str());
    unregister_temp(temp_);
}

void AtomicFile::reserve(unsigned long long bytes) {
#ifdef __linux__
    // Below a MiB the allocation the writes make is cheaper than the extra open and call.
    if (committed_ || bytes < (1ull << 20)) return;
    // Never more than half the space left: a size from an input's header (a lying one) must
    // not fill the disk for everything else while this run writes.
    struct statvfs fs {};
    if (statvfs(temp_.c_str(), &fs) != 0 ||
        bytes > static_cast<unsigned long long>(fs.f_bavail) * fs.f_frsize / 2)
        return;
    // A descriptor of its own (the writer keeps its own): the allocation belongs to the file.
    const int fd = open(temp_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) return;
    // KEEP_SIZE: the blocks lie past the end until written, so a reader of a file cut short
    // never sees bytes that were not written.
    // A refusal may still leave part allocated (ENOSPC midway): commit() gives back either.
    (void)fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, static_cast<off_t>(bytes));
    reserved_ = std::max(reserved_, bytes);
    close(fd);
#else
    (void)bytes;
#endif
}

void AtomicFile::commit() {
    if (committed_) return;
    if (reserved_) {
        // Blocks reserved past what was written stay allocated past the end until the file
        // is truncated; truncating to its own size frees them.
        struct stat st {};
        if (stat(temp_.c_str(), &st) == 0 && static_cast<unsigned long long>(st.st_size) < reserved_) {
            const int fd = open(temp_.c_str(), O_WRONLY | O_CLOEXEC);
            if (fd >= 0) {
                (void)ftruncate(fd, st.st_size);
                close(fd);
            }
        }
    }
    SignalBlock block;
    if (rename(temp_.c_str(), target_.c_str()) != 0) {
        const int err = errno;
        throw Error(target_ + ": cannot replace with the finished file: " + errno_text(err));
    }
    // Unregistered only after the rename: a signal in between then finds no file to remove
    // instead of leaving one behind.
    unregister_temp(temp_);
    committed_ = true;
}

void install_interrupt_cleanup() {
    struct sigaction action {};
    action.sa_handler = remove_temps_and_exit;
    sigemptyset(&action.sa_mask);
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    action.sa_flags = 0;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    // Past a file-size limit (ulimit -f) the kernel sends SIGXFSZ, whose default action kills
    // the process on the spot and leaves the temporary behind. Ignored, the write fails with
    // EFBIG instead, and the ordinary error path removes the temporary and reports it.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGXFSZ, &ignore, nullptr);
}

}  // namespace av
