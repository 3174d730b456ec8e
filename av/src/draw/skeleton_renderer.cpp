#include "av/skeleton_renderer.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "av/error.hpp"
#include "av/motion_clip.hpp"
#include "warp/joint_groups.hpp"

namespace av {
namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr int kUp = 1;  // BVH convention: Y up

// 1, 2 or 5 times a power of ten, near `x`.
double nice_step(double x) {
    if (!(x > 0)) return 1.0;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

struct Camera {
    Vec3 target;
    Vec3 right, depth;      // horizontal unit vectors: screen right, away from the viewer
    double elevation = 0;   // radians the camera looks down
    double scale = 1;       // pixels per file unit
    double cx = 0, cy = 0;  // pixel where the target appears

    // Pixel x, y and depth (larger: further away).
    Vec3 project(const Vec3& p) const {
        const Vec3 d = p - target;
        const double along = d.dot(right), away = d.dot(depth), up = d[kUp];
        const double sy = up * std::cos(elevation) + away * std::sin(elevation);
        const double dz = away * std::cos(elevation) - up * std::sin(elevation);
        return Vec3(cx + along * scale, cy - sy * scale, dz);
    }
};

Vec3 horizontal(double azimuth) { return Vec3(std::cos(azimuth), 0.0, -std::sin(azimuth)); }

Vec3 vec(const warp::Point3& p) { return Vec3(p.x, p.y, p.z); }
warp::Point3 point3(const Vec3& v) { return {v[0], v[1], v[2]}; }

Camera make_camera(const Vec3& target, const SkeletonFraming& framing, const PanelRect& panel) {
    Camera cam;
    cam.target = target;
    cam.right = horizontal(framing.view_azimuth);
    cam.depth = Vec3(0, 1, 0).cross(cam.right);  // up x right points away from the viewer
    cam.elevation = 12.0 * kPi / 180.0;
    cam.scale = 0.72 * panel.height / framing.body_size;
    cam.cx = panel.x + 0.5 * panel.width;
    cam.cy = panel.y + 0.52 * panel.height;
    return cam;
}

// Floor grid on world axes, so it slides under a walking character; it fades out with the
// distance from the character, so its edge never shows.
void draw_floor_grid(cairo_t* cr, const Camera& cam, const SkeletonFraming& framing, const PanelRect& panel) {
    const double cell = nice_step(framing.body_size / 2.0);
    const double reach = std::max(panel.width / cam.scale * 0.6, 3.0 * framing.body_size);
    const double cx0 = std::floor(cam.target[0] / cell) * cell, cz0 = std::floor(cam.target[2] / cell) * cell;
    const int n = static_cast<int>(std::ceil(reach / cell)) + 1;
    const double fy = framing.floor_height;
    cairo_set_line_width(cr, 1.0);
    for (int dir = 0; dir < 2; ++dir)
        for (int k = -n; k <= n; ++k)
            for (int m = -n; m < n; ++m) {
                const double u = k * cell, v0 = m * cell, v1 = (m + 1) * cell;
                const Vec3 a = dir == 0 ? Vec3(cx0 + u, fy, cz0 + v0) : Vec3(cx0 + v0, fy, cz0 + u);
                const Vec3 b = dir == 0 ? Vec3(cx0 + u, fy, cz0 + v1) : Vec3(cx0 + v1, fy, cz0 + u);
                Vec3 mid = 0.5 * (a + b) - cam.target;
                mid[kUp] = 0.0;
                const double fade = 1.0 - mid.norm() / reach;
                if (fade <= 0) continue;
                const double world = dir == 0 ? a[0] : a[2];
                const bool axis = std::abs(world) < 1e-6 * cell;
                cairo_set_source_rgba(cr, 0.55, 0.6, 0.7, (axis ? 0.7 : 0.35) * fade);
                const Vec3 sa = cam.project(a), sb = cam.project(b);
                cairo_move_to(cr, sa[0], sa[1]);
                cairo_line_to(cr, sb[0], sb[1]);
                cairo_stroke(cr);
            }
}

using Bones = std::vector<std::pair<int, int>>;

// Shadow: the bones flattened onto the floor (flat: the points on the floor, projected).
void draw_shadow(cairo_t* cr, const std::vector<Vec3>& flat, const Bones& bones, bool root_on_floor,
                 double width) {
    cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.35);
    cairo_set_line_width(cr, width * 1.4);
    for (const auto& [a, b] : bones) {
        if (a == 0 && root_on_floor) continue;
        cairo_move_to(cr, flat[a][0], flat[a][1]);
        cairo_line_to(cr, flat[b][0], flat[b][1]);
    }
    cairo_stroke(cr);
}

// Bones far to near, so the near limbs cover the far ones; then the joints.
void draw_bones(cairo_t* cr, const std::vector<Vec3>& screen, const Bones& bones,
                const std::vector<int>& side, bool root_on_floor, const Rgba& bone, double width) {
    std::vector<std::size_t> order(bones.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        const auto& bx = bones[x];
        const auto& by = bones[y];
        return screen[bx.first][2] + screen[bx.second][2] > screen[by.first][2] + screen[by.second][2];
    });
    auto colour = [&](int s) {
        if (s > 0) return Rgba{1.0, 0.62, 0.25, 1.0};  // left: orange
        if (s < 0) return Rgba{0.35, 0.7, 1.0, 1.0};   // right: blue
        return bone;
    };
    cairo_set_line_width(cr, width);
    for (std::size_t k : order) {
        const auto& [a, b] = bones[k];
        if (a == 0 && root_on_floor) continue;
        const Rgba c = colour(side[static_cast<std::size_t>(b)]);
        cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
        cairo_move_to(cr, screen[a][0], screen[a][1]);
        cairo_line_to(cr, screen[b][0], screen[b][1]);
        cairo_stroke(cr);
    }
    for (std::size_t i = root_on_floor ? 1 : 0; i < screen.size(); ++i) {
        const Rgba c = colour(side[i]);
        cairo_set_source_rgba(cr, 0.1 + 0.9 * c.r, 0.1 + 0.9 * c.g, 0.1 + 0.9 * c.b, 1.0);
        cairo_arc(cr, screen[i][0], screen[i][1], width * 0.9, 0, 2 * kPi);
        cairo_fill(cr);
    }
}

}  // namespace

SkeletonView::SkeletonView(const Bvh& bvh) {
    if (bvh.joints.empty()) throw Error("preview: the motion has no joints");
    frames_ = bvh.frames();
    if (frames_ == 0) throw Error("preview: the motion has no frames");
    frame_time_ = bvh.frame_time;
    const warp::SkeletonChannels skeleton = skeleton_channels(bvh);

    // Points: every joint, then an end site per joint that has one.
    const std::size_t joints = bvh.joints.size();
    std::vector<int> end_of(joints, -1);
    std::vector<warp::EndSite> end_sites;
    points_ = joints;
    for (std::size_t j = 0; j < joints; ++j)
        if (bvh.joints[j].has_end_site) {
            end_of[j] = static_cast<int>(points_++);
            end_sites.push_back({j, bvh.joints[j].end_offset});
        }
    side_.assign(points_, 0);
    for (std::size_t j = 0; j < joints; ++j) {
        const std::string side = warp::classify_joint_name(bvh.joints[j].name).side;
        const int s = side == "left" ? 1 : side == "right" ? -1 : 0;
        side_[j] = s;
        if (end_of[j] >= 0) side_[static_cast<std::size_t>(end_of[j])] = s;
        if (bvh.joints[j].parent >= 0) bones_.emplace_back(bvh.joints[j].parent, static_cast<int>(j));
        if (end_of[j] >= 0) bones_.emplace_back(static_cast<int>(j), end_of[j]);
    }
    positions_ = warp::skeleton_points(skeleton, bvh.values.data(), frames_, end_sites);

    // The camera follows the root over the ground, averaged over about a second so that the
    // sway of each step does not shake the picture.
    const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(0.5 / frame_time_));
    std::vector<Vec3> prefix(frames_ + 1, Vec3::Zero());
    for (std::size_t f = 0; f < frames_; ++f) {
        Vec3 r = vec(point(f, 0));
        r[kUp] = 0.0;
        prefix[f + 1] = prefix[f] + r;
    }
    smoothed_root_.resize(frames_);
    for (std::size_t f = 0; f < frames_; ++f) {
        const std::size_t lo = f >= half ? f - half : 0, hi = std::min(frames_, f + half + 1);
        smoothed_root_[f] = point3((prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo));
    }
}

SkeletonFraming SkeletonView::framing() const {
    SkeletonFraming fr;
    std::vector<double> heights, spans;
    double lowest = 1e300;
    const std::size_t step = std::max<std::size_t>(1, frames_ / 400);
    for (std::size_t f = 0; f < frames_; f += step) {
        Vec3 lo = vec(point(f, 0)), hi = lo;
        for (std::size_t i = 0; i < points_; ++i) {
            lo = lo.cwiseMin(vec(point(f, i)));
            hi = hi.cwiseMax(vec(point(f, i)));
        }
        heights.push_back(hi[kUp] - lo[kUp]);
        spans.push_back((hi - lo).norm());
    }
    for (std::size_t f = 0; f < frames_; ++f)
        for (std::size_t i = 0; i < points_; ++i) lowest = std::min(lowest, vec(point(f, i))[kUp]);
    // A lying or crouching body is short but still this wide.
    const double height = median(heights), span = median(spans);
    fr.body_size = height > 0.3 * span ? height : 0.5 * span;
    if (!(fr.body_size > 0)) fr.body_size = 1.0;
    fr.floor_height = lowest;
    std::vector<double> root_heights;
    for (std::size_t f = 0; f < frames_; f += step) root_heights.push_back(vec(point(f, 0))[kUp] - lowest);
    fr.root_on_floor = points_ > 2 && median(root_heights) < 0.1 * fr.body_size;

    // Look across the main direction of travel (a walk crosses the screen left to right),
    // turned a little so that depth shows; without travel, a three-quarter front view.
    Vec3 travel = vec(smoothed_root_.back()) - vec(smoothed_root_.front());
    travel[kUp] = 0.0;
    const double turn = 25.0 * kPi / 180.0;
    if (travel.norm() > 0.25 * fr.body_size)
        fr.view_azimuth = std::atan2(-travel[2], travel[0]) - turn;
    else
        fr.view_azimuth = -turn;
    return fr;
}

warp::Point3 SkeletonView::camera_target(std::size_t frame, const SkeletonFraming& framing) const {
    Vec3 t = vec(smoothed_root_[std::min(frame, frames_ - 1)]);
    t[kUp] = framing.floor_height + 0.5 * framing.body_size;
    return point3(t);
}

void SkeletonView::draw(Canvas& canvas, const PanelRect& panel, std::size_t frame,
                        const SkeletonFraming& framing, const Rgba& bone) const {
    frame = std::min(frame, frames_ - 1);
    cairo_t* cr = canvas.context();
    cairo_save(cr);
    cairo_rectangle(cr, panel.x, panel.y, panel.width, panel.height);
    cairo_clip(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_BEST);
    const Camera cam = make_camera(vec(camera_target(frame, framing)), framing, panel);
    draw_floor_grid(cr, cam, framing, panel);

    const double width = std::max(2.0, panel.height / 90.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    std::vector<Vec3> flat(points_), screen(points_);
    for (std::size_t i = 0; i < points_; ++i) {
        Vec3 p = vec(point(frame, i));
        screen[i] = cam.project(p);
        p[kUp] = framing.floor_height;
        flat[i] = cam.project(p);
    }
    draw_shadow(cr, flat, bones_, framing.root_on_floor, width);
    draw_bones(cr, screen, bones_, side_, framing.root_on_floor, bone, width);
    cairo_restore(cr);
}

}  // namespace av
