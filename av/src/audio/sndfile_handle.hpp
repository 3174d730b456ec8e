#pragma once
// What av's libsndfile readers and writers share: the handle, the sample-type questions and the
// checks that turn libsndfile's quiet failures into errors that name the file.
#include <memory>
#include <string>

#include <sndfile.h>

namespace av {

struct SndfileCloser {
    void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfileHandle = std::unique_ptr<SNDFILE, SndfileCloser>;

bool is_integer_pcm(int sample_type);

// Throws av::Error for what libsndfile would report less clearly: missing, a folder, empty.
void check_readable_file(const std::string& path);

// libsndfile shortens a data chunk that claims more than the file holds and says so only in
// its log ("data : 264600 (should be 132278)"); a cut-off file must not pass as a shorter one.
bool log_says_truncated(SNDFILE* file);

}  // namespace av
