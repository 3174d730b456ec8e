#pragma once
// Offline audio stretch: a whole buffer in, a buffer of exactly the requested length out, the
// pitch and texture kept (whole pitch periods repeated or dropped). The same samples as
// `tfwarp stretch` writes for the same float input.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tfwarp/export.hpp"
#include "tfwarp/time_map.hpp"

namespace tfwarp {

// Planar float samples at one rate: channels[c][frame], every channel the same length.
struct Audio {
    double rate = 0.0;
    std::vector<std::vector<float>> channels;

    std::size_t frames() const { return channels.empty() ? 0 : channels.front().size(); }
    double seconds() const { return rate > 0 ? static_cast<double>(frames()) / rate : 0.0; }
};

// How long the output is: exactly one of these, as `tfwarp stretch` takes --factor,
// --duration, --length or --timemap (with time_map, duration places the map's end).
struct TFWARP_API StretchTarget {
    std::optional<double> factor;                    // output duration = factor x input duration
    std::optional<double> duration;                  // output seconds
    std::optional<long long> length;                 // output frames
    std::optional<std::vector<TimePoint>> time_map;  // (input s, output s) pairs

    static StretchTarget by_factor(double factor);
    static StretchTarget by_duration(double seconds);
    static StretchTarget by_length(long long frames);
    static StretchTarget by_time_map(std::vector<TimePoint> points);
};

struct StretchOptions {
    std::size_t window = 0;  // > 0: the paper's fixed windows of this many frames; 0: adaptive
    unsigned threads = 1;    // sections warped at once; the same samples for any count
};

// Audio accepts output/input ratios (and time map rates) in [0.05, 20], as the CLI does; outside
// them, and for an empty buffer or channels of unequal length, Error with the CLI's message.
TFWARP_API Audio stretch(const Audio& input, const StretchTarget& target, const StretchOptions& options = {});

// The warning the CLI prints for this request ("" when none): audio keeps its quality for
// ratios in [0.25, 4]; beyond them joins become audible. Throws as stretch does.
TFWARP_API std::string quality_warning(std::size_t input_frames, double rate, const StretchTarget& target);

// The exact output length stretch gives `input_frames` frames at `rate` (throws as stretch does).
TFWARP_API std::size_t stretched_length(std::size_t input_frames, double rate, const StretchTarget& target);

}  // namespace tfwarp
