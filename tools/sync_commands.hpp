#pragma once
// `tfwarp sync` (fit a stream to another's duration, optionally through markers) and
// `tfwarp align` (time-varying dub-to-guide alignment), design §7. Registered in main.cpp like
// the commands of commands.hpp.
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "option_checks.hpp"
#include "warp/dtw.hpp"

namespace tfwarp {

struct SyncRequest {
    std::string input, output, reference;
    std::string ref_stream;              // "", "audio" or "video"
    std::optional<std::string> markers;  // CSV in_s,ref_s
    std::string method = "lct";          // "lct" or "resample"
    std::string report;                  // JSON path, empty = none
    bool beats = false;
    unsigned threads = 0;  // --threads for the stretch; 0 = threads_or_default
    FilmOptions film;      // OUT a film: its picture and audio (film_commands.cpp)
};

struct AlignRequest {
    std::string guide, dub, output;
    double max_shift = warp::DtwParams{}.max_shift_seconds;
    double max_rate = warp::DtwParams{}.max_rate;
    std::string map_out, map_in;
    std::vector<SecondsRange> protect;       // --protect BEGIN-END, dub seconds
    std::vector<std::string> retime_motion;  // empty or {IN, OUT}
    std::string report;
    bool force = false;            // write even when the dub does not match the guide
    double min_confidence = 0.45;  // bench: unrelated speech ~0.3, noisy matching dubs ~0.8
    unsigned threads = 0;          // --threads for the warp; 0 = threads_or_default
    FilmOptions film;              // OUT a film: GUIDE's picture with the dub laid in
};

RunCommand add_sync_command(CLI::App& app);
RunCommand add_align_command(CLI::App& app);

}  // namespace tfwarp
