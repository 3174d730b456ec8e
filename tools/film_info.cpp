// tfwarp info FILM: every stream of a media file with a picture.
#include <cstdio>

#include "av/film.hpp"
#include "av/media_plugin.hpp"
#include "commands.hpp"
#include "film_commands.hpp"
#include "film_report.hpp"
#include "report_json.hpp"
#include "stretch_target.hpp"

namespace tfwarp {
namespace {

FilmStreamReport stream_report(const std::string& path, const av::MediaStream& s) {
    FilmStreamReport r;
    r.index = s.index;
    r.type = s.type;
    r.codec = s.codec;
    r.start_seconds = s.start_time;
    r.duration_seconds = s.duration;
    r.rate = s.sample_rate;
    r.channels = s.channels;
    r.language = s.language;
    if (s.type == "video") {
        const av::FilmVideo v = av::media_plugin().probe_film_video(path, s.index);
        r.width = v.width;
        r.height = v.height;
        r.fps = v.fps.num > 0 ? static_cast<double>(v.fps.num) / v.fps.den : 0.0;
        r.variable_frame_rate = v.variable_rate;
        r.frames = v.frames;
        r.rotation = v.rotation;
        r.duration_seconds = v.seconds;
    }
    return r;
}

void print_stream(const FilmStreamReport& s) {
    if (s.type == "video") {
        std::printf("  stream %d: video, %s, %dx%d, %s fps%s, %lld frames, %.3f s%s\n", s.index,
                    s.codec.c_str(), s.width, s.height, format_number(s.fps).c_str(),
                    s.variable_frame_rate ? " (variable)" : "", s.frames, s.duration_seconds,
                    s.rotation != 0 ? (", rotation " + format_number(s.rotation) + " degrees").c_str() : "");
    } else if (s.type == "audio") {
        std::printf("  stream %d: audio, %s, %d Hz, %d channel%s, %.3f s%s\n", s.index, s.codec.c_str(),
                    s.rate, s.channels, s.channels == 1 ? "" : "s", s.duration_seconds,
                    s.language.empty() ? "" : (", language " + s.language).c_str());
    } else {
        std::printf("  stream %d: %s, %s\n", s.index, s.type.c_str(), s.codec.c_str());
    }
}

}  // namespace

bool has_picture(const std::string& path) {
    if (!av::is_film_path(path)) return false;
    for (const av::MediaStream& s : av::media_plugin().probe_media(path).streams)
        if (s.type == "video") return true;
    return false;
}

int run_info_film(const InfoRequest& request) {
    const av::MediaInfo info = av::media_plugin().probe_media(request.input);
    FilmInfoReport report;
    report.input = request.input;
    report.container = info.container;
    report.duration_seconds = info.duration();
    for (const av::MediaStream& s : info.streams) report.streams.push_back(stream_report(request.input, s));
    if (request.json) {
        std::fputs(report_json(report).c_str(), stdout);
        return 0;
    }
    std::printf("%s: film, %s, %.3f s, %zu stream%s\n", request.input.c_str(), report.container.c_str(),
                report.duration_seconds, report.streams.size(), report.streams.size() == 1 ? "" : "s");
    for (const FilmStreamReport& s : report.streams) print_stream(s);
    return 0;
}

}  // namespace tfwarp
