#include "draw/curve_panel.hpp"

#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

namespace av {
namespace {

const Rgba kPanel{0.11, 0.12, 0.15, 1};
const Rgba kText{0.86, 0.88, 0.92, 1};
const Rgba kDim{0.55, 0.58, 0.64, 1};
const Rgba kLips{0.62, 0.22, 0.24, 1};
const Rgba kMouth{0.32, 0.04, 0.08, 1};

int find_mouth_column(const CurveTable& t) {
    for (std::size_t c = 0; c < t.names.size(); ++c) {
        std::string n = t.names[c];
        for (char& ch : n) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (n.find("mouth") != std::string::npos || n.find("jaw") != std::string::npos)
            return static_cast<int>(c);
    }
    return -1;
}

void fill_ellipse(cairo_t* cr, double cx, double cy, double rx, double ry, const Rgba& c) {
    cairo_save(cr);
    cairo_translate(cr, cx, cy);
    cairo_scale(cr, rx, ry);
    cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
    cairo_restore(cr);
    cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
    cairo_fill(cr);
}

}  // namespace

CurvePanel::CurvePanel(const CurveTable& table) : table_(table), mouth_(find_mouth_column(table)) {
    for (const auto& column : table.columns) {
        const auto [lo, hi] = std::minmax_element(column.begin(), column.end());
        low_.push_back(lo == column.end() ? 0.0 : *lo);
        high_.push_back(hi == column.end() ? 0.0 : *hi);
    }
}

double CurvePanel::seconds() const {
    return table_.rate > 0 ? std::max(0.0, table_.start_time) + table_.frames() / table_.rate : 0.0;
}

double CurvePanel::value(std::size_t curve, double seconds) const {
    const std::vector<double>& v = table_.columns[curve];
    if (v.empty()) return 0.0;
    const double f = std::clamp((seconds - table_.start_time) * table_.rate, 0.0, v.size() - 1.0);
    const auto i = static_cast<std::size_t>(f);
    const double w = f - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] + w * (v[i + 1] - v[i]) : v[i];
}

double CurvePanel::mouth_opening(double seconds) const {
    if (mouth_ < 0) return 0.0;
    const auto c = static_cast<std::size_t>(mouth_);
    const double v = value(c, seconds);
    // A 0..1 track is an opening as it stands; any other range is scaled to its own extremes.
    if (low_[c] >= 0.0 && high_[c] <= 1.0) return v;
    return high_[c] > low_[c] ? (v - low_[c]) / (high_[c] - low_[c]) : 0.0;
}

void CurvePanel::draw_face(Canvas& canvas, const PanelRect& a, double font, double seconds) const {
    cairo_t* cr = canvas.context();
    const double r = 0.42 * std::min(a.width, a.height - 1.5 * font);
    const double cx = a.x + a.width / 2, cy = a.y + (a.height - 1.5 * font) / 2;
    fill_ellipse(cr, cx, cy, r * 0.86, r, Rgba{0.93, 0.79, 0.64, 1});
    for (double side : {-1.0, 1.0}) {
        fill_ellipse(cr, cx + side * 0.33 * r, cy - 0.25 * r, 0.13 * r, 0.09 * r, Rgba{1, 1, 1, 1});
        fill_ellipse(cr, cx + side * 0.33 * r, cy - 0.25 * r, 0.06 * r, 0.06 * r, Rgba{0.15, 0.16, 0.2, 1});
    }
    // The lips part by the opening; a closed mouth is a thin line.
    const double open = std::clamp(mouth_opening(seconds), 0.0, 1.0);
    const double mouth_y = cy + 0.45 * r;
    fill_ellipse(cr, cx, mouth_y, 0.36 * r, 0.04 * r + 0.28 * r * open, kLips);
    fill_ellipse(cr, cx, mouth_y, 0.3 * r, 0.01 * r + 0.24 * r * open, kMouth);
    const auto c = static_cast<std::size_t>(mouth_);
    char buf[32];
    std::snprintf(buf, sizeof buf, " %.2f", value(c, seconds));
    canvas.text(cx, a.y + a.height - 0.4 * font, table_.names[c] + buf, font * 0.85, kDim, 0.5);
}

void CurvePanel::draw_bars(Canvas& canvas, const PanelRect& a, double font, double seconds) const {
    const double row = 1.6 * font, names = std::round(0.35 * a.width);
    double y = a.y;
    for (std::size_t c = 0; c < table_.columns.size() && y + row <= a.y + a.height + 0.5; ++c) {
        if (static_cast<int>(c) == mouth_) continue;
        const double span = high_[c] - low_[c];
        const double share = span > 0 ? std::clamp((value(c, seconds) - low_[c]) / span, 0.0, 1.0) : 0.0;
        const double bar_x = a.x + names, bar_w = a.width - names;
        canvas.fill_rect(bar_x, y + 0.25 * row, bar_w, 0.5 * row, Rgba{0.2, 0.22, 0.27, 1});
        canvas.fill_rect(bar_x, y + 0.25 * row, bar_w * share, 0.5 * row, Rgba{0.45, 0.7, 0.95, 1});
        canvas.text(a.x, y + 0.5 * row + 0.3 * font, table_.names[c], font * 0.85, kText);
        y += row;
    }
}

void CurvePanel::draw(Canvas& canvas, const PanelRect& p, double top, double font, double seconds) const {
    canvas.fill_rect(p.x, p.y, p.width, p.height, kPanel);
    const std::size_t others = table_.columns.size() - (mouth_ >= 0 ? 1 : 0);
    const double inset = std::max(4.0, font * 0.5);
    PanelRect area{p.x + inset, p.y + top, p.width - 2 * inset, p.height - top - inset};
    if (area.width <= 0 || area.height <= 0) return;
    if (mouth_ < 0) return draw_bars(canvas, area, font, seconds);
    // The face above, as many bars as fit in the lower third below it.
    const double bars = std::min(static_cast<double>(others) * 1.6 * font, area.height / 3);
    draw_face(canvas, PanelRect{area.x, area.y, area.width, area.height - bars}, font, seconds);
    if (bars > 0)
        draw_bars(canvas, PanelRect{area.x, area.y + area.height - bars, area.width, bars}, font, seconds);
}

}  // namespace av
