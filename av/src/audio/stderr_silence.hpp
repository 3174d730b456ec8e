#pragma once
#include <string>

// libsndfile decodes MP3 with libmpg123, which prints its complaints about a damaged stream
// ("Note: Illegal Audio-MPEG-Header ...", a dozen lines for one bad file) straight to stderr;
// libsndfile gives no handle to quiet it. While one of these guards lives, file descriptor 2
// points to /dev/null, so tfwarp's own one-line error is the only thing the user sees.
//
// Why not decode MP3 through FFmpeg, whose log av_log_set_level quiets? Its decoder and its
// handling of the encoder delay differ from libmpg123's: every MP3 input would give other
// samples and another length, and outputs would change. The guard is held only around one
// libsndfile call (an open, or one block's read); lines other threads print in that moment
// are lost with the library's, which is why it is not held for longer, nor for a stream whose
// first bytes name another container (a WAV piped in slowly would keep it for the wait).
namespace av {

// False when `head`, a stream's first bytes, begins with the magic of a container libsndfile
// reads without libmpg123 (RIFF/RF64 WAV, AIFF, FLAC, Ogg, AU, CAF, W64).
bool may_be_mpeg(const std::string& head);

class StderrSilence {
public:
    // on = false: does nothing (a stream libsndfile does not decode with libmpg123).
    explicit StderrSilence(bool on = true);
    ~StderrSilence();
    StderrSilence(const StderrSilence&) = delete;
    StderrSilence& operator=(const StderrSilence&) = delete;

private:
    bool on_ = false;
};

}  // namespace av
