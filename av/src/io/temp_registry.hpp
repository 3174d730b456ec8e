#pragma once
// The process's live temporary files, which the signal handlers remove, and the calling
// thread's FileSet. Both are process-wide: the media plugin (libtfwarp_media.so) links its own
// copy of av, so at load time it is handed the executable's (tfwarp_share_process_files), and
// a temporary the plugin creates is then removed on a signal like any other.
#include <string>

#include <signal.h>

namespace av {
class FileSet;
}

namespace av::detail {

// Adds a path that the handlers remove; the table grows without a bound. `lock_fd` (or -1) is
// a descriptor of the file holding its flock: kept open while the path is registered, closed
// by unregister_temp, so the file counts as live (av/atomic_file.hpp) exactly that long.
void register_temp(const std::string& path, int lock_fd = -1);
void unregister_temp(const std::string& path);

// The calling thread's current FileSet (nullptr: outputs commit one by one).
FileSet*& current_file_set();

// Blocks every signal that removes the temporaries, for its lifetime, so a registry change and
// the file-system call it describes happen together as far as a handler is concerned.
class SignalBlock {
public:
    SignalBlock();
    ~SignalBlock();
    SignalBlock(const SignalBlock&) = delete;
    SignalBlock& operator=(const SignalBlock&) = delete;

private:
    sigset_t old_;
};

// The signals whose default action ends the process and that a handler can catch, but not the
// faults a sanitizer reports (SIGSEGV, SIGILL, SIGFPE); SIGBUS is here because a mapped input
// that shrinks raises it.
const int* terminating_signals(int& count);

// Async-signal-safe: unlinks every live temporary.
void remove_live_temps();

}  // namespace av::detail

// Called by the executable on the plugin it loads, with what process_files_of_host() returns.
extern "C" void tfwarp_share_process_files(void* host);

namespace av::detail {
void* process_files_of_host();
}
