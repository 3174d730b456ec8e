#pragma once
// A CSV parameter track in a preview panel, at the track's value for a time: a mouth curve
// (the first column whose name holds "mouth" or "jaw") as a simple face whose mouth opens with
// it, so lip-sync can be judged by eye; every other curve as a bar between its lowest and
// highest value.
#include <string>
#include <vector>

#include "av/canvas.hpp"
#include "av/motion_csv.hpp"
#include "av/skeleton_renderer.hpp"  // PanelRect

namespace av {

class CurvePanel {
public:
    explicit CurvePanel(const CurveTable& table);

    // Seconds from time 0 to the end of the last frame.
    double seconds() const;
    double rate() const { return table_.rate; }
    // Curve `curve` at `seconds`, linear between frames, held before the first and after the last.
    double value(std::size_t curve, double seconds) const;
    // The mouth curve's opening at `seconds`, 0 (closed) .. 1; 0 without a mouth curve.
    double mouth_opening(double seconds) const;

    // Draws the face and the bars into `panel` (below a label strip `top` pixels high).
    void draw(Canvas& canvas, const PanelRect& panel, double top, double font, double seconds) const;

private:
    void draw_face(Canvas& canvas, const PanelRect& area, double font, double seconds) const;
    void draw_bars(Canvas& canvas, const PanelRect& area, double font, double seconds) const;

    const CurveTable& table_;
    int mouth_ = -1;                  // column of the mouth curve, -1: none
    std::vector<double> low_, high_;  // per curve: its range over the track
};

}  // namespace av
