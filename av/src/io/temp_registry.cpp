#include "temp_registry.hpp"

#include <atomic>
#include <climits>
#include <cstring>
#include <vector>

#include <pthread.h>
#include <unistd.h>

namespace av::detail {
namespace {

// A signal handler can only touch lock-free atomics and memory that stays put, so the table is
// a list of slots that are never freed, only reused: each guarded by a state word (free ->
// claimed while being written -> live).
constexpr int kSlotFree = 0, kSlotClaimed = 1, kSlotLive = 2;

struct Slot {
    std::atomic<int> state{kSlotFree};
    std::atomic<Slot*> next{nullptr};
    int lock_fd = -1;  // the descriptor whose flock marks the temporary live
    char path[PATH_MAX] = {};
};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs lock-free atomics");
static_assert(std::atomic<Slot*>::is_always_lock_free, "signal handler needs lock-free atomics");

// What the executable and its plugin share. Constant-initialised: no start-up constructor.
struct ProcessFiles {
    std::atomic<Slot*> head{nullptr};
    FileSet*& (*current_set)() = nullptr;
};

FileSet*& this_copys_current_set() {
    thread_local FileSet* current = nullptr;
    return current;
}

ProcessFiles g_own{nullptr, &this_copys_current_set};
std::atomic<ProcessFiles*> g_files{&g_own};

ProcessFiles& files() { return *g_files.load(std::memory_order_acquire); }

const int kTerminating[] = {SIGHUP,  SIGINT,    SIGQUIT, SIGTERM, SIGPIPE, SIGALRM,   SIGUSR1, SIGUSR2,
                            SIGXCPU, SIGVTALRM, SIGPROF, SIGIO,   SIGPWR,  SIGSTKFLT, SIGABRT, SIGBUS};

}  // namespace

const int* terminating_signals(int& count) {
    count = static_cast<int>(sizeof kTerminating / sizeof kTerminating[0]);
    return kTerminating;
}

SignalBlock::SignalBlock() {
    sigset_t set;
    sigemptyset(&set);
    int n = 0;
    const int* sigs = terminating_signals(n);
    for (int i = 0; i < n; ++i)
        if (sigs[i] != SIGBUS && sigs[i] != SIGABRT) sigaddset(&set, sigs[i]);
    for (int s = SIGRTMIN; s <= SIGRTMAX; ++s) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
}

SignalBlock::~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

void register_temp(const std::string& path, int lock_fd) {
    if (path.size() >= PATH_MAX) {  // removed by its owner only, not on a signal
        if (lock_fd >= 0) close(lock_fd);
        return;
    }
    ProcessFiles& f = files();
    Slot* slot = nullptr;
    for (Slot* s = f.head.load(); s && !slot; s = s->next.load()) {
        int expected = kSlotFree;
        if (s->state.compare_exchange_strong(expected, kSlotClaimed)) slot = s;
    }
    if (!slot) {
        slot = new Slot;  // never freed: a handler may be walking the list
        slot->state.store(kSlotClaimed);
        Slot* head = f.head.load();
        do slot->next.store(head);
        while (!f.head.compare_exchange_weak(head, slot));
    }
    std::memcpy(slot->path, path.c_str(), path.size() + 1);
    slot->lock_fd = lock_fd;
    slot->state.store(kSlotLive);
}

void unregister_temp(const std::string& path) {
    for (Slot* s = files().head.load(); s; s = s->next.load()) {
        if (s->state.load() == kSlotLive && path == s->path) {
            // Closed before the slot is free for reuse: the lock ends with the registration.
            if (s->lock_fd >= 0) close(s->lock_fd);
            s->lock_fd = -1;
            s->state.store(kSlotFree);
            return;
        }
    }
}

void remove_live_temps() {
    for (Slot* s = files().head.load(); s; s = s->next.load())
        if (s->state.load() == kSlotLive) unlink(s->path);
}

FileSet*& current_file_set() { return files().current_set(); }

void* process_files_of_host() { return &files(); }

}  // namespace av::detail

extern "C" __attribute__((visibility("default"))) void tfwarp_share_process_files(void* host) {
    if (host)
        av::detail::g_files.store(static_cast<av::detail::ProcessFiles*>(host), std::memory_order_release);
}
