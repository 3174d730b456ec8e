#pragma once
// The options of the commands that write a film (.mp4/.m4v/.mov/.mkv): how a retimed picture is
// made and encoded, and which audio goes into it.
#include <string>

#include <CLI/CLI.hpp>

namespace tfwarp {

struct FilmOptions {
    // Output frame k shows the input frame on screen at map⁻¹ of its middle (nearest), or the
    // two frames around map⁻¹ of its start mixed by distance (blend). Nearest is the default:
    // every frame stays a real picture of the film, so a mouth shape or a cut is never a
    // double exposure; blend smooths the judder of repeated frames in slow pans.
    std::string frames = "nearest";
    int crf = 23;                   // x264's constant rate factor (0 .. 51, lower is better)
    std::string preset = "medium";  // x264's preset
    std::string audio;              // sync of a film: ref | own | both ("": ref)
    bool keep_original = false;     // a laid-in dub: the film's own audio as further tracks
    std::string language;           // ISO 639-2 tag of the new audio track
    int stream = -1;                // align: the film's dialogue stream (-1: its best audio)
};

// --frames, --crf, --preset: for commands that retime a picture.
void add_film_encode_options(CLI::App* cmd, FilmOptions& options);
// --keep-original, --language: for commands that lay audio into a film.
void add_film_audio_options(CLI::App* cmd, FilmOptions& options);

}  // namespace tfwarp
