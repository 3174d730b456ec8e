#include "audio/stderr_silence.hpp"

#include <cstdio>
#include <mutex>

#include <fcntl.h>
#include <unistd.h>

namespace av {
namespace {

// One redirection for the process, however many guards overlap (threads of a batch): the
// first saves fd 2 and points it to /dev/null, the last puts it back.
std::mutex g_mutex;
int g_depth = 0;
int g_saved = -1;

}  // namespace

bool may_be_mpeg(const std::string& head) {
    static const char* const kOthers[] = {"RIFF", "RIFX", "RF64", "FORM", "fLaC",
                                          "OggS", ".snd", "caff", "riff"};
    for (const char* magic : kOthers)
        if (head.compare(0, 4, magic) == 0) return false;
    return true;
}

StderrSilence::StderrSilence(bool on) {
    if (!on) return;
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_depth == 0) {
        std::fflush(stderr);
        const int null_fd = open("/dev/null", O_WRONLY | O_CLOEXEC);
        const int saved = null_fd >= 0 ? fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 0) : -1;
        if (saved < 0 || dup2(null_fd, STDERR_FILENO) < 0) {
            if (saved >= 0) close(saved);
            if (null_fd >= 0) close(null_fd);
            return;  // stderr stays as it is: a noisy library beats a lost descriptor
        }
        close(null_fd);
        g_saved = saved;
    }
    ++g_depth;
    on_ = true;
}

StderrSilence::~StderrSilence() {
    if (!on_) return;
    std::lock_guard<std::mutex> lock(g_mutex);
    if (--g_depth > 0) return;
    std::fflush(stderr);
    dup2(g_saved, STDERR_FILENO);
    close(g_saved);
    g_saved = -1;
}

}  // namespace av
