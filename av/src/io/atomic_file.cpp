#include "av/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "temp_registry.hpp"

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

// Temporaries are named ".tfw<pid>-XXXXXX" plus the target's extension (a muxer may choose its
// container by it): short, so that any name the folder takes can be a target. A live one holds
// an exclusive flock on itself for as long as it is registered; one left by a process killed
// outright (SIGKILL) holds none. A lock, unlike a pid, means the same in every PID namespace
// sharing the folder (a container, a sandbox): a pid there may name another process, or none.
constexpr const char* kTempPrefix = ".tfw";
constexpr std::size_t kMaxKeptExtension = 12;

std::string temp_pattern(const std::string& folder, const std::string& name, int& suffix_length) {
    const auto dot = name.find_last_of('.');
    std::string ext = dot == std::string::npos || dot == 0 ? std::string() : name.substr(dot);
    if (ext.size() > kMaxKeptExtension) ext.clear();
    suffix_length = static_cast<int>(ext.size());
    return folder + "/" + kTempPrefix + std::to_string(getpid()) + "-XXXXXX" + ext;
}

// True when `name` has the shape of one of our temporaries.
bool is_temp_name(const char* name) {
    const std::size_t prefix = std::strlen(kTempPrefix);
    if (std::strncmp(name, kTempPrefix, prefix) != 0) return false;
    char* end = nullptr;
    const long pid = std::strtol(name + prefix, &end, 10);
    return end != name + prefix && *end == '-' && pid > 0 && pid <= INT_MAX;
}

// Removes `name` when it is a regular file of this user that nobody holds locked. The lock is
// taken before the unlink and held across it, so a creator that locks after (see
// create_locked_temp) finds its file unlinked, not a file that looks live and is gone.
void remove_if_unlocked(int dir_fd, const char* name) {
    const int fd = openat(dir_fd, name, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {
    }, now{};
    if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_uid == geteuid() &&
        flock(fd, LOCK_EX | LOCK_NB) == 0 && fstatat(dir_fd, name, &now, AT_SYMLINK_NOFOLLOW) == 0 &&
        now.st_dev == st.st_dev && now.st_ino == st.st_ino)
        (void)unlinkat(dir_fd, name, 0);
    close(fd);
}

// Removes, once per folder and process, the temporaries that no live process holds (their
// owner was killed by a signal no handler sees). Only the user's own files.
void remove_stale_temps(const std::string& folder) {
    static std::mutex mutex;
    static std::set<std::string> swept;
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (!swept.insert(folder).second) return;
    }
    std::unique_ptr<DIR, int (*)(DIR*)> dir(opendir(folder.c_str()), &closedir);
    if (!dir) return;
    const int dir_fd = dirfd(dir.get());
    while (const dirent* e = readdir(dir.get()))
        if (is_temp_name(e->d_name)) remove_if_unlocked(dir_fd, e->d_name);
}

// mkstemps, then the file's lock; returns the locked descriptor. A sweep in another process
// may take the lock first and remove the file: then it is unlinked by the time the lock comes
// (the sweep holds it across the unlink), and a fresh name is tried.
int create_locked_temp(std::string& path, const std::string& pattern, int suffix_length) {
    for (;;) {
        path = pattern;
        const int fd = mkstemps(&path[0], suffix_length);
        if (fd < 0) return -1;
        // A file system without locks (ENOLCK) refuses the sweep's lock too: never swept.
        struct stat st {};
        if (flock(fd, LOCK_EX) != 0 || fstat(fd, &st) != 0 || st.st_nlink > 0) return fd;
        close(fd);
    }
}

extern "C" void remove_temps_and_exit(int sig) {
    detail::remove_live_temps();
    if (sig == SIGBUS) {
        // A mapped input cut short by another process while it was read.
        static const char kMessage[] = "tfwarp: error: an input file was truncated while it was being read\n";
        (void)!write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
        _exit(2);
    }
    if (sig == SIGABRT) {
        signal(SIGABRT, SIG_DFL);
        raise(SIGABRT);
    }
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

AtomicFile::AtomicFile(const std::string& target) : target_(target), set_(FileSet::current()) {
    std::string folder, name;
    split_path(target, folder, name);
    if (name.empty()) throw Error(target + ": is a directory");
    if (set_) set_->claim_output(target);
    remove_stale_temps(folder);
    int suffix_length = 0;
    const std::string pattern = temp_pattern(folder, name, suffix_length);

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

    detail::SignalBlock block;
    std::string path;
    const int fd = create_locked_temp(path, pattern, suffix_length);
    if (fd < 0) {
        const int err = errno;
        throw Error(target + ": cannot create a temporary file in " + folder + ": " + errno_text(err));
    }
    fchmod(fd, mode);
    // The registry keeps the descriptor, and with it the lock, until the file is renamed or
    // removed.
    detail::register_temp(path, fd);
    temp_ = path;
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    detail::SignalBlock block;
    unlink(temp_.c_str());
    detail::unregister_temp(temp_);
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
    if (set_) {
        // Renamed with the command's other outputs, once all of them are complete.
        set_->stage(temp_, target_);
        committed_ = true;
        return;
    }
    detail::SignalBlock block;
    if (rename(temp_.c_str(), target_.c_str()) != 0) {
        const int err = errno;
        throw Error(target_ + ": cannot replace with the finished file: " + errno_text(err));
    }
    // Unregistered only after the rename: a signal in between then finds no file to remove
    // instead of leaving one behind.
    detail::unregister_temp(temp_);
    committed_ = true;
}

void install_interrupt_cleanup() {
    int count = 0;
    const int* signals = detail::terminating_signals(count);
    struct sigaction action {};
    action.sa_handler = remove_temps_and_exit;
    sigemptyset(&action.sa_mask);
    for (int i = 0; i < count; ++i) sigaddset(&action.sa_mask, signals[i]);
    action.sa_flags = 0;
    for (int i = 0; i < count; ++i) {
        // A signal ignored by whoever started the process (nohup: SIGHUP) stays ignored.
        struct sigaction old {};
        if (sigaction(signals[i], nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        sigaction(signals[i], &action, nullptr);
    }
    for (int s = SIGRTMIN; s <= SIGRTMAX; ++s) {
        struct sigaction old {};
        if (sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) sigaction(s, &action, nullptr);
    }
    // Past a file-size limit (ulimit -f) the kernel sends SIGXFSZ, whose default action kills
    // the process on the spot and leaves the temporary behind. Ignored, the write fails with
    // EFBIG instead, and the ordinary error path removes the temporary and reports it.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGXFSZ, &ignore, nullptr);
}

}  // namespace av
