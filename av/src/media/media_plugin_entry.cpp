// The one symbol libtfwarp_media.so exports: its table of entry points (see media_plugin.hpp).
#include "av/canvas.hpp"
#include "av/media_plugin.hpp"

namespace av {
namespace {

void save_plot_png(const std::string& path, const PlotPicture& picture) {
    Canvas canvas(picture.width, picture.height);
    canvas.clear(picture.background);
    for (const PlotPanel& p : picture.panels) {
        if (p.tf)
            draw_tf_plot(canvas, p.area, p.tf_plot);
        else
            draw_line_plot(canvas, p.area, p.line);
    }
    canvas.save_png(path);
}

MediaPlugin make_table() {
    quiet_ffmpeg_log();  // loaded once per process: FFmpeg is quiet before its first call
    MediaPlugin t;
    t.decode_audio = &decode_audio;
    t.probe_media = &probe_media;
    t.rational_frame_rate = &rational_frame_rate;
    t.render_preview = &render_preview;
    t.save_plot_png = &save_plot_png;
    t.probe_film_video = &probe_film_video;
    t.write_film_copy = &write_film_copy;
    t.write_film_retimed = &write_film_retimed;
    return t;
}

}  // namespace
}  // namespace av

extern "C" __attribute__((visibility("default"))) const av::MediaPlugin* tfwarp_media_plugin() {
    static const av::MediaPlugin table = av::make_table();
    return &table;
}
