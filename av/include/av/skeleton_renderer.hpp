#pragma once
// Draws a BVH skeleton with cairo, frame by frame: bones and joints (anti-aliased), a floor
// grid and the skeleton's shadow, seen by an orthographic camera that follows the root's
// travel (smoothed over about a second) so a walk stays in frame, scaled to the skeleton's
// size whatever its units (metres, centimetres, inches).
#include <cstddef>
#include <string>
#include <vector>

#include "av/bvh.hpp"
#include "av/canvas.hpp"
#include "warp/skeleton_points.hpp"

namespace av {

struct PanelRect {
    double x = 0, y = 0, width = 0, height = 0;  // pixels
};

// How big the body is and which way the camera looks; one for both panels of a side-by-side
// view, so the input and the warped motion are drawn to the same scale.
struct SkeletonFraming {
    double body_size = 1.0;     // median standing height (file units)
    double floor_height = 0.0;  // lowest point over the whole motion (up axis)
    double view_azimuth = 0.0;  // radians about the up axis: screen right = (cos, 0, -sin) rotated
    // The root is a ground marker below the pelvis (some exporters' "Root"/"reference"
    // joint): its bone to the pelvis is not drawn.
    bool root_on_floor = false;
};

class SkeletonView {
public:
    // Runs forward kinematics over every frame up front. Throws av::Error for a BVH without
    // joints or frames.
    explicit SkeletonView(const Bvh& bvh);

    std::size_t frames() const { return frames_; }
    double frame_time() const { return frame_time_; }
    // Body size, floor and a camera direction looking across the main direction of travel.
    SkeletonFraming framing() const;
    // A joint's world position at a frame (joints in file order; end sites follow them).
    const warp::Point3& point(std::size_t frame, std::size_t index) const {
        return positions_[frame * points_ + index];
    }
    std::size_t point_count() const { return points_; }

    // Draws frame `frame` (clamped to the last one) into `panel` of `canvas`; `bone` colours
    // the centre line, left limbs are warmer and right limbs cooler.
    void draw(Canvas& canvas, const PanelRect& panel, std::size_t frame, const SkeletonFraming& framing,
              const Rgba& bone) const;

    // The camera's look-at point (up axis at mid body) for a frame: root travel smoothed.
    warp::Point3 camera_target(std::size_t frame, const SkeletonFraming& framing) const;

private:
    std::size_t frames_ = 0, points_ = 0;
    double frame_time_ = 0;
    std::vector<warp::Point3> positions_;      // frames_ x points_
    std::vector<std::pair<int, int>> bones_;   // point index pairs
    std::vector<int> side_;                    // per point: -1 right, 0 centre, +1 left
    std::vector<warp::Point3> smoothed_root_;  // per frame: root ground position, smoothed
};

}  // namespace av
