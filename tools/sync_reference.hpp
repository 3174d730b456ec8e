#pragma once
// The duration `sync` fits IN to: REF's motion frames, audio samples, or the duration of a
// media file's stream (--ref-stream).
#include <string>

#include "sync_commands.hpp"

namespace tfwarp {

struct Reference {
    double seconds = 0.0;
    std::string kind;       // "audio", "motion", "media"
    double rate = 0.0;      // samples or frames per second, 0 for a container duration
    long long frames = -1;  // exact count where known
    std::string which;      // how the duration was chosen
};

// Throws av::Error "<REF>: ..." when REF has no duration for the stream asked for.
Reference probe_reference(const SyncRequest& request);

}  // namespace tfwarp
