#include "warp/time_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "warp/error.hpp"

namespace warp {

namespace {

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

// Linear interpolation on a strictly increasing table, clamped at the ends.
template <class Key, class Value>
double interpolate(const std::vector<TimePoint>& pts, double x, Key key, Value value) {
    if (x <= key(pts.front())) return value(pts.front());
    if (x >= key(pts.back())) return value(pts.back());
    auto it =
        std::upper_bound(pts.begin(), pts.end(), x, [&](double v, const TimePoint& p) { return v < key(p); });
    const TimePoint& b = *it;
    const TimePoint& a = *(it - 1);
    const double t = (x - key(a)) / (key(b) - key(a));
    return value(a) + t * (value(b) - value(a));
}

double in_of(const TimePoint& p) { return p.input_seconds; }
double out_of(const TimePoint& p) { return p.output_seconds; }

}  // namespace

TimeMap TimeMap::from_factor(double factor, double input_seconds) {
    if (!finite_positive(factor)) throw Error("the stretch factor must be a positive number");
    return from_durations(input_seconds, factor * input_seconds);
}

TimeMap TimeMap::from_durations(double input_seconds, double output_seconds) {
    if (!finite_positive(input_seconds)) throw Error("the input is empty");
    if (!finite_positive(output_seconds)) throw Error("the output duration must be positive");
    return TimeMap({{0.0, 0.0}, {input_seconds, output_seconds}});
}

TimeMap TimeMap::from_points(std::vector<TimePoint> points, double input_seconds, double output_seconds) {
    if (!finite_positive(input_seconds)) throw Error("the input is empty");
    if (points.empty()) throw Error("the time map is empty");
    for (std::size_t i = 0; i < points.size(); ++i) {
        const TimePoint& p = points[i];
        const std::string where = "time map pair " + std::to_string(i + 1);
        if (!std::isfinite(p.input_seconds) || !std::isfinite(p.output_seconds))
            throw Error(where + " is not a pair of finite numbers");
        if (p.input_seconds < 0 || p.output_seconds < 0) throw Error(where + " is negative");
        if (i > 0 && (p.input_seconds <= points[i - 1].input_seconds ||
                      p.output_seconds <= points[i - 1].output_seconds))
            throw Error(where + " goes backwards: the map must increase in both times");
        if (p.input_seconds > input_seconds * (1.0 + 1e-9))
            throw Error(where + " lies past the end of the input (" + std::to_string(input_seconds) + " s)");
    }
    if (points.front().input_seconds > 0.0 || points.front().output_seconds > 0.0) {
        if (points.front().input_seconds == 0.0 || points.front().output_seconds == 0.0)
            throw Error("time map pair 1 must start at (0, 0) or lie after it in both times");
        points.insert(points.begin(), TimePoint{0.0, 0.0});
    }
    const TimePoint last = points.back();
    if (last.input_seconds < input_seconds) {
        const double end =
            output_seconds > 0 ? output_seconds : last.output_seconds + (input_seconds - last.input_seconds);
        if (!(end > last.output_seconds))
            throw Error("the output duration ends before the time map's last pair");
        points.push_back({input_seconds, end});
    } else {
        points.back().input_seconds = input_seconds;
        if (output_seconds > 0) {
            if (!(output_seconds > points[points.size() - 2].output_seconds))
                throw Error("the output duration ends before the time map's last pair");
            points.back().output_seconds = output_seconds;
        }
    }
    if (points.size() < 2) throw Error("the time map is empty");
    // Steps so small that a local rate (or its inverse) overflows would make every later
    // computation infinite; the commands bound the rate more tightly, the engine at least here.
    for (std::size_t i = 1; i < points.size(); ++i) {
        const double din = points[i].input_seconds - points[i - 1].input_seconds;
        const double dout = points[i].output_seconds - points[i - 1].output_seconds;
        if (!std::isfinite(dout / din) || !std::isfinite(din / dout) || !(dout / din > 0.0))
            throw Error("time map segment " + std::to_string(i) + " has an infinite local rate");
    }
    return TimeMap(std::move(points));
}

TimeMap TimeMap::from_points_with_lead(std::vector<TimePoint> points, double input_seconds,
                                       double output_seconds) {
    if (points.size() < 2 || (points.front().input_seconds > 0) == (points.front().output_seconds > 0))
        return from_points(std::move(points), input_seconds, output_seconds);
    const TimePoint lead = points.front();
    const TimePoint next = points[1];
    if (!(lead.input_seconds >= 0 && lead.output_seconds >= 0 && next.input_seconds > lead.input_seconds &&
          next.output_seconds > lead.output_seconds))
        throw Error("time map pair 2 goes backwards: the map must increase in both times");
    points.erase(points.begin());
    // The rest is checked as an ordinary map; its (0, 0) then gives way to the lead.
    TimeMap m = from_points(std::move(points), input_seconds, output_seconds);
    m.points_.front() = lead;
    const double rate =
        (next.output_seconds - lead.output_seconds) / (next.input_seconds - lead.input_seconds);
    if (!std::isfinite(rate) || !std::isfinite(1.0 / rate) || !(rate > 0.0))
        throw Error("time map segment 1 has an infinite local rate");
    return m;
}

double TimeMap::output_of_input(double t) const { return interpolate(points_, t, in_of, out_of); }
double TimeMap::input_of_output(double t) const { return interpolate(points_, t, out_of, in_of); }

double TimeMap::min_rate() const {
    double r = INFINITY;
    for (std::size_t i = 1; i < points_.size(); ++i)
        r = std::min(r, (points_[i].output_seconds - points_[i - 1].output_seconds) /
                            (points_[i].input_seconds - points_[i - 1].input_seconds));
    return r;
}

double TimeMap::max_rate() const {
    double r = 0.0;
    for (std::size_t i = 1; i < points_.size(); ++i)
        r = std::max(r, (points_[i].output_seconds - points_[i - 1].output_seconds) /
                            (points_[i].input_seconds - points_[i - 1].input_seconds));
    return r;
}

TimeMap TimeMap::inverse() const {
    std::vector<TimePoint> swapped;
    swapped.reserve(points_.size());
    for (const TimePoint& p : points_) swapped.push_back({p.output_seconds, p.input_seconds});
    return TimeMap(std::move(swapped));
}

}  // namespace warp
