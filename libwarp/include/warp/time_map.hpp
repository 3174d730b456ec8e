#pragma once
// A monotone piecewise-linear map between input time and output time, in seconds (design §2).
// Every way of asking for a duration becomes one: a factor, a target length, (in, out) pairs,
// markers, a DTW path.
#include <cstddef>
#include <vector>

namespace warp {

struct TimePoint {
    double input_seconds = 0.0;
    double output_seconds = 0.0;
};

class TimeMap {
public:
    // Output duration = factor x input duration. Throws warp::Error unless factor > 0, finite.
    static TimeMap from_factor(double factor, double input_seconds);
    // The whole input mapped linearly onto [0, output_seconds].
    static TimeMap from_durations(double input_seconds, double output_seconds);
    // Pairs strictly increasing in both coordinates and finite; (0, 0) is added when absent.
    // When the last pair ends before the input does, the rest of the input follows at rate 1,
    // or, with output_seconds > 0, is mapped linearly to end there. Pairs past the input's end
    // are an error. Throws warp::Error naming the offending pair (1-based).
    static TimeMap from_points(std::vector<TimePoint> points, double input_seconds,
                               double output_seconds = 0.0);
    // As from_points, but the first pair may lie on an axis: (x, 0) cuts the input before x,
    // (0, y) holds the input's first instant until y. For a map that must put an input instant
    // on an output one that no rate from (0, 0) within bounds reaches.
    static TimeMap from_points_with_lead(std::vector<TimePoint> points, double input_seconds,
                                         double output_seconds = 0.0);

    double output_of_input(double input_seconds) const;  // clamped to the map's ends
    double input_of_output(double output_seconds) const;
    double input_seconds() const { return points_.back().input_seconds; }
    double output_seconds() const { return points_.back().output_seconds; }
    // Smallest and largest local rate d(out)/d(in) over the map.
    double min_rate() const;
    double max_rate() const;
    const std::vector<TimePoint>& points() const { return points_; }
    // The map with input and output exchanged (for retiming curves made for the other stream).
    TimeMap inverse() const;

private:
    explicit TimeMap(std::vector<TimePoint> points) : points_(std::move(points)) {}
    std::vector<TimePoint> points_;
};

}  // namespace warp
