#pragma once
// FFmpeg and cairo live in a plugin (libtfwarp_media.so) loaded on first use: linked into
// tfwarp they would cost every run the time and memory of loading over a hundred libraries, although only
// MP4/MKV/MP3 input, `preview` and `plot` need them. media_plugin() dlopen()s it once and
// hands out this table; the plugin's av::Error exceptions reach the caller as av::Error (one
// libstdc++, type_info compared by name).
#include <cstdint>
#include <string>
#include <vector>

#include "av/film.hpp"
#include "av/media_audio.hpp"
#include "av/plot.hpp"
#include "av/preview.hpp"

namespace av {

// One panel of a `tfwarp plot` picture: a line plot, or a time x frequency image when `tf`.
struct PlotPanel {
    PanelRect area;
    bool tf = false;
    LinePlot line;
    TfPlot tf_plot;
};

struct PlotPicture {
    int width = 0, height = 0;
    Rgba background{1, 1, 1, 1};
    std::vector<PlotPanel> panels;
};

// Bumped when an entry changes meaning; new entries go at the end (and raise `size`).
constexpr uint32_t kMediaPluginVersion = 4;

struct MediaPlugin {
    uint32_t size = sizeof(MediaPlugin);
    uint32_t version = kMediaPluginVersion;
    DecodedAudio (*decode_audio)(const std::string& path, int stream_index) = nullptr;
    MediaInfo (*probe_media)(const std::string& path) = nullptr;
    Rational (*rational_frame_rate)(double frames_per_second) = nullptr;
    PreviewResult (*render_preview)(const PreviewInput& input, const PreviewParams& params) = nullptr;
    // Draws the panels and writes a PNG atomically; throws av::Error "<path>: …".
    void (*save_plot_png)(const std::string& path, const PlotPicture& picture) = nullptr;
    // Films (av/film.hpp).
    FilmVideo (*probe_film_video)(const std::string& path, int stream) = nullptr;
    FilmWriteResult (*write_film_copy)(const FilmCopyParams& params) = nullptr;
    FilmWriteResult (*write_film_retimed)(const FilmRetimeParams& params) = nullptr;
};

// The plugin's table, loaded on the first call (thread-safe) from the running executable's
// folder, then the folder it was built in. FFmpeg's own logging is silenced on load (our
// errors say what it would print). Throws av::Error naming the file when it cannot be loaded.
const MediaPlugin& media_plugin();

// The plugin's file name, and the one C symbol it exports (returns its table).
constexpr const char* kMediaPluginFile = "libtfwarp_media.so";
constexpr const char* kMediaPluginEntry = "tfwarp_media_plugin";

}  // namespace av
