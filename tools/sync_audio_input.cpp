#include "sync_audio_input.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "av/error.hpp"
#include "av/media_audio.hpp"

namespace tfwarp {

namespace {

bool sndfile_extension(const std::string& path) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos) return false;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == "wav" || ext == "flac" || ext == "ogg" || ext == "oga" || ext == "aif" ||
           ext == "aiff" || ext == "au" || ext == "caf" || ext == "w64";
}

}  // namespace

float peak_level(const warp::Track& track) {
    float peak = 0.0f;
    for (const auto& ch : track.channels)
        for (float v : ch) peak = std::max(peak, std::abs(v));
    return peak;
}

SyncAudio read_sync_audio(const std::string& path, const std::string& role) {
    SyncAudio out;
    try {
        av::AudioFile f = av::read_audio_file(path);
        out.track = std::move(f.track);
        out.format = f.format;
        out.decoder = "libsndfile";
    } catch (const av::Error& sndfile_error) {
        // A file libsndfile should read but cannot (empty, truncated) keeps its message.
        if (sndfile_extension(path)) throw;
        av::DecodedAudio d = av::decode_audio(path);
        out.track = std::move(d.track);
        out.decoder = d.codec;
    }
    if (out.track.frames() == 0) throw av::Error(path + ": the " + role + " has no samples");
    if (peak_level(out.track) < 1e-4f)
        throw av::Error(path + ": the " + role + " is silent (peak below -80 dBFS)");
    return out;
}

}  // namespace tfwarp
