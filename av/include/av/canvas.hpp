#pragma once
// A cairo drawing surface for preview frames and plots: an owned image surface and context,
// its pixels as straight RGBA (what Mp4Writer takes), and PNG output. Drawing code in av/
// includes <cairo.h> and draws on context(); this header only names cairo's types.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace av {

struct Rgba {
    double r = 0, g = 0, b = 0, a = 1;  // 0..1
};

class Canvas {
public:
    // An opaque-black width x height surface; throws av::Error when cairo cannot make it.
    Canvas(int width, int height);
    ~Canvas();
    Canvas(const Canvas&) = delete;
    Canvas& operator=(const Canvas&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    cairo_t* context() { return cr_.get(); }

    void clear(Rgba color);
    void fill_rect(double x, double y, double w, double h, Rgba color);
    // `s` in DejaVu Sans of `size` pixels, its baseline at y; `align` 0 puts its left end at x,
    // 1 its right end, 0.5 its middle.
    void text(double x, double y, const std::string& s, double size, Rgba color, double align = 0);

    // The current pixels as straight (not premultiplied) RGBA, R first, rows of 4 * width()
    // bytes, top row first. Valid until the next call.
    const uint8_t* rgba();
    int rgba_stride() const { return 4 * width_; }

    // Writes a PNG atomically (temporary file, then rename); throws av::Error "<path>: …".
    void save_png(const std::string& path);

private:
    struct CairoDeleter {
        void operator()(cairo_t* cr) const;
        void operator()(cairo_surface_t* s) const;
    };
    int width_, height_;
    std::unique_ptr<cairo_surface_t, CairoDeleter> surface_;  // declared first: outlives cr_
    std::unique_ptr<cairo_t, CairoDeleter> cr_;
    std::vector<uint8_t> rgba_;
};

}  // namespace av
