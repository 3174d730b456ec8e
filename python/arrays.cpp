#include "arrays.hpp"

#include <cstring>

namespace tfwarp_python {

std::vector<std::vector<float>> planar_of(const FloatArray& samples) {
    if (samples.ndim() != 1 && samples.ndim() != 2)
        throw py::value_error("samples must be a 1-D array (frames) or a 2-D array (frames x channels)");
    const std::size_t frames = static_cast<std::size_t>(samples.shape(0));
    const std::size_t channels = samples.ndim() == 2 ? static_cast<std::size_t>(samples.shape(1)) : 1;
    std::vector<std::vector<float>> planar(channels, std::vector<float>(frames));
    const float* data = samples.data();
    for (std::size_t t = 0; t < frames; ++t)
        for (std::size_t c = 0; c < channels; ++c) planar[c][t] = data[t * channels + c];
    return planar;
}

py::array_t<float> array_of(const std::vector<std::vector<float>>& channels, bool mono) {
    const std::size_t n = channels.size();
    const std::size_t frames = n ? channels.front().size() : 0;
    const auto f = static_cast<py::ssize_t>(frames), c = static_cast<py::ssize_t>(n);
    py::array_t<float> out = mono && n == 1 ? py::array_t<float>(std::vector<py::ssize_t>{f})
                                            : py::array_t<float>(std::vector<py::ssize_t>{f, c});
    float* data = out.mutable_data();
    for (std::size_t t = 0; t < frames; ++t)
        for (std::size_t c = 0; c < n; ++c) data[t * n + c] = channels[c][t];
    return out;
}

std::vector<tfwarp::TimePoint> points_of(const py::object& pairs) {
    const py::array_t<double, py::array::c_style | py::array::forcecast> a =
        py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pairs);
    if (!a || a.ndim() != 2 || a.shape(1) != 2)
        throw py::value_error("time_map must be a sequence of (input_s, output_s) pairs");
    std::vector<tfwarp::TimePoint> points;
    for (py::ssize_t i = 0; i < a.shape(0); ++i) points.push_back({a.at(i, 0), a.at(i, 1)});
    return points;
}

py::array_t<double> array_of(const std::vector<tfwarp::TimePoint>& points) {
    py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(points.size()), 2});
    for (std::size_t i = 0; i < points.size(); ++i) {
        out.mutable_at(static_cast<py::ssize_t>(i), 0) = points[i].input_seconds;
        out.mutable_at(static_cast<py::ssize_t>(i), 1) = points[i].output_seconds;
    }
    return out;
}

tfwarp::StretchTarget target_of(std::optional<double> factor, std::optional<double> duration,
                                std::optional<long long> length, std::optional<py::object> time_map) {
    tfwarp::StretchTarget t;
    t.factor = factor;
    t.duration = duration;
    t.length = length;
    if (time_map && !time_map->is_none()) t.time_map = points_of(*time_map);
    return t;
}

}  // namespace tfwarp_python
