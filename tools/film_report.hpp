#pragma once
// What a command that wrote a film did (--report), and `info`'s listing of a film's streams.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tfwarp {

struct FilmReport {
    std::string input, output, reference;
    std::string picture;  // "retimed" or "copied"
    std::string frames;   // nearest | blend, for a retimed picture
    double input_seconds = 0.0, output_seconds = 0.0;
    long long input_frames = 0, output_frames = 0;
    double fps = 0.0;
    double factor = 0.0;                   // output / input duration
    std::vector<std::string> audio;        // where each written audio track came from, in order
    std::vector<long long> audio_samples;  // per new (encoded) track
    long long copied_packets = 0;
    double timing_ms = 0.0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FilmReport, input, output, reference, picture, frames, input_seconds,
                                   output_seconds, input_frames, output_frames, fps, factor, audio,
                                   audio_samples, copied_packets, timing_ms)

struct FilmStreamReport {
    int index = 0;
    std::string type, codec;
    double start_seconds = 0.0, duration_seconds = 0.0;
    // video
    int width = 0, height = 0;
    double fps = 0.0;
    bool variable_frame_rate = false;
    long long frames = 0;
    double rotation = 0.0;
    // audio
    int rate = 0, channels = 0;
    std::string language;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FilmStreamReport, index, type, codec, start_seconds, duration_seconds,
                                   width, height, fps, variable_frame_rate, frames, rotation, rate, channels,
                                   language)

struct FilmInfoReport {
    std::string input;
    std::string kind = "film";
    std::string container;
    double duration_seconds = 0.0;
    std::vector<FilmStreamReport> streams;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FilmInfoReport, input, kind, container, duration_seconds, streams)

}  // namespace tfwarp
