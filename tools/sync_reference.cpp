#include "sync_reference.hpp"

#include "av/audio_file.hpp"
#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "av/media_plugin.hpp"
#include "motion_retime.hpp"
#include "stream_kind.hpp"

namespace tfwarp {

Reference probe_reference(const SyncRequest& request) {
    Reference ref;
    if (is_motion_path(request.reference)) {
        if (!request.ref_stream.empty())
            throw av::Error("--ref-stream applies to media files, not to motion");
        const RetimeResult m = probe_motion_file(request.reference);
        ref.seconds = m.input_seconds;
        ref.kind = "motion";
        ref.rate = m.rate;
        ref.frames = static_cast<long long>(m.input_frames);
        ref.which = "motion frames";
        return ref;
    }
    if (request.ref_stream.empty() || request.ref_stream == "audio") {
        try {
            const av::AudioInfo info = av::probe_audio_file(request.reference);
            ref.seconds = info.seconds;
            ref.kind = "audio";
            ref.rate = info.rate;
            ref.frames = static_cast<long long>(info.frames);
            ref.which = "audio samples";
            if (info.frames == 0) throw av::Error(request.reference + ": the reference has no samples");
            return ref;
        } catch (const av::Error&) {
            // A WAV/FLAC/OGG/AIFF that libsndfile refuses (truncated, empty) is broken, not a
            // container for FFmpeg to guess at; anything else goes to FFmpeg below.
            if (av::is_sndfile_extension(request.reference)) throw;
        }
    }
    const av::MediaInfo info = av::media_plugin().probe_media(request.reference);
    ref.kind = "media";
    if (request.ref_stream == "audio") {
        ref.seconds = info.audio_duration;
        ref.which = "the audio stream";
        for (const av::MediaStream& s : info.streams)
            if (s.type == "audio" && s.is_default) ref.rate = s.sample_rate;
    } else if (request.ref_stream == "video") {
        ref.seconds = info.video_duration;
        ref.which = "the video stream";
        for (const av::MediaStream& s : info.streams)
            if (s.type == "video" && s.is_default) ref.rate = s.fps;
    } else {
        ref.seconds = info.duration();
        ref.which = "the longest stream";
    }
    if (!(ref.seconds > 0))
        throw av::Error(request.reference + ": no duration for " + ref.which +
                        (request.ref_stream.empty() ? "" : " (is there one?)"));
    return ref;
}

}  // namespace tfwarp
