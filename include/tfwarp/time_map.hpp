#pragma once
// A monotone piecewise-linear map from input seconds to output seconds: how a stretch places
// each moment of its input, and what align returns (dub seconds to guide seconds).
#include <memory>
#include <vector>

#include "tfwarp/export.hpp"

namespace tfwarp {

struct TimePoint {
    double input_seconds = 0.0;
    double output_seconds = 0.0;
};

class TFWARP_API TimeMap {
public:
    // Output duration = factor x input duration. Throws Error unless factor > 0 and finite.
    static TimeMap from_factor(double factor, double input_seconds);
    // The whole input mapped linearly onto [0, output_seconds].
    static TimeMap from_durations(double input_seconds, double output_seconds);
    // Pairs strictly increasing in both coordinates; (0, 0) is added when absent. The input after
    // the last pair follows at rate 1, or with output_seconds > 0 is mapped linearly to end
    // there. Throws Error naming the offending pair (1-based).
    static TimeMap from_points(std::vector<TimePoint> points, double input_seconds,
                               double output_seconds = 0.0);

    TimeMap(const TimeMap&);
    TimeMap& operator=(const TimeMap&);
    ~TimeMap();

    double output_of_input(double input_seconds) const;  // clamped to the map's ends
    double input_of_output(double output_seconds) const;
    double input_seconds() const;
    double output_seconds() const;
    double min_rate() const;  // smallest local d(out)/d(in)
    double max_rate() const;
    std::vector<TimePoint> points() const;
    TimeMap inverse() const;  // input and output exchanged

    struct Impl;
    explicit TimeMap(std::unique_ptr<Impl> impl);
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace tfwarp
