// The Python module tfwarp._tfwarp (imported by the tfwarp package): the public C++ interface
// with numpy arrays. Error becomes ValueError, FileError OSError, both with the command's message.
#include "arrays.hpp"
#include "tfwarp/error.hpp"
#include "tfwarp/time_map.hpp"
#include "tfwarp/version.hpp"

namespace tfwarp_python {

void bind_time_map(py::module_& m) {
    using tfwarp::TimeMap;
    py::class_<TimeMap>(m, "TimeMap", "A monotone piecewise-linear map from input to output seconds.")
        .def_static("from_factor", &TimeMap::from_factor, py::arg("factor"), py::arg("input_seconds"))
        .def_static("from_durations", &TimeMap::from_durations, py::arg("input_seconds"),
                    py::arg("output_seconds"))
        .def_static(
            "from_points",
            [](const py::object& pairs, double input_seconds, double output_seconds) {
                return TimeMap::from_points(points_of(pairs), input_seconds, output_seconds);
            },
            py::arg("points"), py::arg("input_seconds"), py::arg("output_seconds") = 0.0)
        .def("output_of_input", &TimeMap::output_of_input, py::arg("input_seconds"))
        .def("input_of_output", &TimeMap::input_of_output, py::arg("output_seconds"))
        .def_property_readonly("input_seconds", &TimeMap::input_seconds)
        .def_property_readonly("output_seconds", &TimeMap::output_seconds)
        .def_property_readonly("min_rate", &TimeMap::min_rate)
        .def_property_readonly("max_rate", &TimeMap::max_rate)
        .def_property_readonly("points", [](const TimeMap& t) { return array_of(t.points()); })
        .def("inverse", &TimeMap::inverse);
}

}  // namespace tfwarp_python

PYBIND11_MODULE(_tfwarp, m) {
    namespace tp = tfwarp_python;
    m.doc() = "tfwarp: time-warping of audio and motion by whole cycles";
    m.attr("__version__") = tfwarp::version();
    pybind11::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const tfwarp::FileError& e) {
            PyErr_SetString(PyExc_OSError, e.what());
        } catch (const tfwarp::Error& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });
    tp::bind_time_map(m);
    tp::bind_audio(m);
    tp::bind_motion(m);
}
