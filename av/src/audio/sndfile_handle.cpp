#include "audio/sndfile_handle.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <sys/stat.h>

#include "av/error.hpp"
#include "av/file_set.hpp"

namespace av {

bool is_integer_pcm(int sample_type) {
    switch (sample_type) {
        case SF_FORMAT_PCM_S8:
        case SF_FORMAT_PCM_U8:
        case SF_FORMAT_PCM_16:
        case SF_FORMAT_PCM_24:
        case SF_FORMAT_PCM_32:
            return true;
        default:
            return false;
    }
}

void check_readable_file(const std::string& path) {
    note_input(path);
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) {
        const int err = errno;
        if (err == ENOENT) throw Error(path + ": no such file");
        throw Error(path + ": " + std::strerror(err));
    }
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, not an audio file");
    if (S_ISREG(st.st_mode) && st.st_size == 0) throw Error(path + ": file is empty");
}

bool log_says_truncated(SNDFILE* file) {
    char log[8192] = {0};
    sf_command(file, SFC_GET_LOG_INFO, log, sizeof log - 1);
    for (const char* line = log; *line;) {
        const char* end = std::strchr(line, '\n');
        const std::string text(line, end ? end : line + std::strlen(line));
        line = end ? end + 1 : line + text.size();
        const auto first = text.find_first_not_of(' ');
        const auto should = text.find("(should be ");
        const auto colon = text.find(':');
        if (first == std::string::npos || should == std::string::npos || colon == std::string::npos) continue;
        if (text.compare(first, 4, "data") != 0 && text.compare(first, 4, "SSND") != 0) continue;
        if (std::atoll(text.c_str() + colon + 1) > std::atoll(text.c_str() + should + 11)) return true;
    }
    return false;
}

}  // namespace av
