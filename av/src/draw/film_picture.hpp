#pragma once
// A film's picture in a preview panel: the picture on screen at a film time, decoded forward
// one frame at a time (never the whole film in memory), scaled to fit the panel with its
// display aspect kept, and turned upright as the stream's rotation says.
#include <memory>
#include <string>

#include "av/canvas.hpp"
#include "av/film.hpp"
#include "av/skeleton_renderer.hpp"  // PanelRect

namespace av {

class FilmPicture {
public:
    // Opens stream `video.stream` of `path` (what probe_film_video said of it); throws
    // av::Error "<path>: ..." when it cannot be decoded.
    FilmPicture(const std::string& path, const FilmVideo& video);
    ~FilmPicture();
    FilmPicture(const FilmPicture&) = delete;
    FilmPicture& operator=(const FilmPicture&) = delete;

    // Draws the picture on screen at `seconds` (film time: 0 is the first frame) centred in
    // `panel`. Times must not go back between calls.
    void draw(Canvas& canvas, const PanelRect& panel, double seconds);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace av
