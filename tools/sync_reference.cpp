#include "sync_reference.hpp"

#include "av/audio_file.hpp"
#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "av/media_plugin.hpp"
#include "motion_retime.hpp"
#include "stream_kind.hpp"

namespace tfwarp {

Reference probe_reference(const SyncRequest& r) {
    Reference ref;
    if (is_motion_path(r.reference)) {
        if (!r.ref_stream.empty()) throw av::Error("--ref-stream applies to media files, not to motion");
        const RetimeResult m = probe_motion_file(r.reference);
        ref.seconds = m.input_seconds;
        ref.kind = "motion";
        ref.rate = m.rate;
        ref.frames = static_cast<long long>(m.input_frames);
        ref.which = "motion frames";
        return ref;
    }
    if (r.ref_stream.empty() || r.ref_stream == "audio") {
        try {
            const av::AudioInfo info = av::probe_audio_file(r.reference);
            ref.seconds = info.seconds;
            ref.kind = "audio";
            ref.rate = info.rate;
            ref.frames = static_cast<long long>(info.frames);
            ref.which = "audio samples";
            if (info.frames == 0) throw av::Error(r.reference + ": the reference has no samples");
            return ref;
        } catch (const av::Error&) {
            // A WAV/FLAC/OGG/AIFF that libsndfile refuses (truncated, empty) is broken, not a
            // container for FFmpeg to guess at; anything else goes to FFmpeg below.
            if (av::is_sndfile_extension(r.reference)) throw;
        }
    }
    const av::MediaInfo info = av::media_plugin().probe_media(r.reference);
    ref.kind = "media";
    if (r.ref_stream == "audio") {
        ref.seconds = info.audio_duration;
        ref.which = "the audio stream";
        for (const av::MediaStream& s : info.streams)
            if (s.type == "audio" && s.is_default) ref.rate = s.sample_rate;
    } else if (r.ref_stream == "video") {
        ref.seconds = info.video_duration;
        ref.which = "the video stream";
        for (const av::MediaStream& s : info.streams)
            if (s.type == "video" && s.is_default) ref.rate = s.fps;
    } else {
        ref.seconds = info.duration();
        ref.which = "the longest stream";
    }
    if (!(ref.seconds > 0))
        throw av::Error(r.reference + ": no duration for " + ref.which +
                        (r.ref_stream.empty() ? "" : " (is there one?)"));
    return ref;
}

}  // namespace tfwarp
