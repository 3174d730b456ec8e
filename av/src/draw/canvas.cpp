#include "av/canvas.hpp"

#include <cairo.h>

#include <cstring>

#include "av/atomic_file.hpp"
#include "av/error.hpp"

namespace av {

void Canvas::CairoDeleter::operator()(cairo_t* cr) const { cairo_destroy(cr); }
void Canvas::CairoDeleter::operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }

Canvas::Canvas(int width, int height) : width_(width), height_(height) {
    if (width <= 0 || height <= 0)
        throw Error("canvas: size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is not positive");
    // cairo never returns null: failures come back as objects in an error state.
    surface_.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
    if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
        throw Error("canvas: cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                    " surface: " + cairo_status_to_string(cairo_surface_status(surface_.get())));
    cr_.reset(cairo_create(surface_.get()));
    if (cairo_status(cr_.get()) != CAIRO_STATUS_SUCCESS)
        throw Error(std::string("canvas: cannot draw: ") + cairo_status_to_string(cairo_status(cr_.get())));
    clear(Rgba{0, 0, 0, 1});
}

Canvas::~Canvas() = default;

void Canvas::clear(Rgba c) {
    cairo_save(cr_.get());
    cairo_set_operator(cr_.get(), CAIRO_OPERATOR_SOURCE);
    cairo_set_source_rgba(cr_.get(), c.r, c.g, c.b, c.a);
    cairo_paint(cr_.get());
    cairo_restore(cr_.get());
}

void Canvas::fill_rect(double x, double y, double w, double h, Rgba c) {
    cairo_save(cr_.get());
    cairo_set_source_rgba(cr_.get(), c.r, c.g, c.b, c.a);
    cairo_rectangle(cr_.get(), x, y, w, h);
    cairo_fill(cr_.get());
    cairo_restore(cr_.get());
}

void Canvas::text(double x, double y, const std::string& s, double size, Rgba c, double align) {
    cairo_t* cr = cr_.get();
    cairo_save(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
    cairo_move_to(cr, x - align * e.x_advance, y);
    cairo_show_text(cr, s.c_str());
    cairo_restore(cr);
}

const uint8_t* Canvas::rgba() {
    cairo_surface_flush(surface_.get());
    const unsigned char* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    rgba_.resize(static_cast<std::size_t>(width_) * height_ * 4);
    for (int y = 0; y < height_; ++y) {
        // ARGB32 is one native-endian 32-bit word per pixel, colour premultiplied by alpha.
        const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
        uint8_t* out = &rgba_[static_cast<std::size_t>(y) * width_ * 4];
        for (int x = 0; x < width_; ++x, out += 4) {
            const uint32_t px = row[x];
            const uint32_t a = px >> 24;
            uint32_t r = (px >> 16) & 0xff, g = (px >> 8) & 0xff, b = px & 0xff;
            if (a != 0 && a != 255) {
                r = (r * 255 + a / 2) / a;
                g = (g * 255 + a / 2) / a;
                b = (b * 255 + a / 2) / a;
            }
            out[0] = static_cast<uint8_t>(r);
            out[1] = static_cast<uint8_t>(g);
            out[2] = static_cast<uint8_t>(b);
            out[3] = static_cast<uint8_t>(a);
        }
    }
    return rgba_.data();
}

void Canvas::save_png(const std::string& path) {
    AtomicFile out(path);
    cairo_surface_flush(surface_.get());
    cairo_status_t st = cairo_surface_write_to_png(surface_.get(), out.temp_path().c_str());
    if (st != CAIRO_STATUS_SUCCESS) throw Error(path + ": cannot write PNG: " + cairo_status_to_string(st));
    out.commit();
}

}  // namespace av
