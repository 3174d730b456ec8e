#include "tfwarp/time_map.hpp"

#include "facade.hpp"

namespace tfwarp {
namespace {

std::vector<warp::TimePoint> engine_points(const std::vector<TimePoint>& points) {
    std::vector<warp::TimePoint> out;
    out.reserve(points.size());
    for (const TimePoint& p : points) out.push_back({p.input_seconds, p.output_seconds});
    return out;
}

}  // namespace

TimeMap::TimeMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TimeMap::TimeMap(const TimeMap& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
TimeMap& TimeMap::operator=(const TimeMap& other) {
    if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
    return *this;
}
TimeMap::~TimeMap() = default;

TimeMap TimeMap::from_factor(double factor, double input_seconds) {
    return translate_errors([&] { return wrap_map(warp::TimeMap::from_factor(factor, input_seconds)); });
}

TimeMap TimeMap::from_durations(double input_seconds, double output_seconds) {
    return translate_errors(
        [&] { return wrap_map(warp::TimeMap::from_durations(input_seconds, output_seconds)); });
}

TimeMap TimeMap::from_points(std::vector<TimePoint> points, double input_seconds, double output_seconds) {
    return translate_errors([&] {
        return wrap_map(warp::TimeMap::from_points(engine_points(points), input_seconds, output_seconds));
    });
}

double TimeMap::output_of_input(double input_seconds) const {
    return impl_->map.output_of_input(input_seconds);
}
double TimeMap::input_of_output(double output_seconds) const {
    return impl_->map.input_of_output(output_seconds);
}
double TimeMap::input_seconds() const { return impl_->map.input_seconds(); }
double TimeMap::output_seconds() const { return impl_->map.output_seconds(); }
double TimeMap::min_rate() const { return impl_->map.min_rate(); }
double TimeMap::max_rate() const { return impl_->map.max_rate(); }

std::vector<TimePoint> TimeMap::points() const {
    std::vector<TimePoint> out;
    for (const warp::TimePoint& p : impl_->map.points()) out.push_back({p.input_seconds, p.output_seconds});
    return out;
}

TimeMap TimeMap::inverse() const { return wrap_map(impl_->map.inverse()); }

}  // namespace tfwarp
