#pragma once
// numpy arrays to and from the library's planar channels: samples are frames (mono, 1-D) or
// frames x channels (2-D), converted to float32 on the way in.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <optional>
#include <vector>

#include "tfwarp/audio.hpp"

namespace tfwarp_python {

namespace py = pybind11;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// channels[c][frame] of a 1-D or 2-D array; throws ValueError for any other shape.
std::vector<std::vector<float>> planar_of(const FloatArray& samples);

// The planar channels as frames x channels (or 1-D frames when `mono`).
py::array_t<float> array_of(const std::vector<std::vector<float>>& channels, bool mono);

// The stretch keywords (factor, duration, length, time_map) as a target; the engine checks that
// exactly one was given.
tfwarp::StretchTarget target_of(std::optional<double> factor, std::optional<double> duration,
                                std::optional<long long> length, std::optional<py::object> time_map);

std::vector<tfwarp::TimePoint> points_of(const py::object& pairs);
py::array_t<double> array_of(const std::vector<tfwarp::TimePoint>& points);

void bind_audio(py::module_& m);
void bind_motion(py::module_& m);
void bind_time_map(py::module_& m);

}  // namespace tfwarp_python
