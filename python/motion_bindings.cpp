// tfwarp.Motion, read_bvh / write_bvh, stretch_motion, loop_motion and motion_cycle: the motion
// keeps its hierarchy; its channels are a frames x channels float32 array.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "arrays.hpp"
#include "tfwarp/cycle.hpp"
#include "tfwarp/motion.hpp"

namespace tfwarp_python {
namespace {

using OptDouble = std::optional<double>;
using OptLong = std::optional<long long>;

tfwarp::MotionOptions options_of(const std::string& root, const std::string& feet, const std::string& method,
                                 OptLong window, std::optional<unsigned> threads) {
    tfwarp::MotionOptions o;
    if (root != "travel" && root != "inplace")
        throw py::value_error("--root " + root + ": expected travel or inplace");
    if (feet != "lock" && feet != "free") throw py::value_error("--feet " + feet + ": expected lock or free");
    if (method != "lct" && method != "resample")
        throw py::value_error("--method " + method + ": expected lct or resample");
    if (window && *window < 0) throw py::value_error("--window " + std::to_string(*window) + " must be >= 0");
    o.root = root == "travel" ? tfwarp::RootMode::Travel : tfwarp::RootMode::InPlace;
    o.feet = feet == "lock" ? tfwarp::FeetMode::Lock : tfwarp::FeetMode::Free;
    o.method = method == "lct" ? tfwarp::MotionMethod::Lct : tfwarp::MotionMethod::Resample;
    o.window = window ? static_cast<std::size_t>(*window) : 0;
    o.threads = threads.value_or(1);
    return o;
}

py::dict joint_dict(const tfwarp::Joint& j) {
    return py::dict(py::arg("name") = j.name, py::arg("parent") = j.parent, py::arg("offset") = j.offset,
                    py::arg("channels") = j.channels, py::arg("has_end_site") = j.has_end_site,
                    py::arg("end_offset") = j.end_offset);
}

tfwarp::Joint joint_of(const py::dict& d) {
    tfwarp::Joint j;
    j.name = d["name"].cast<std::string>();
    j.parent = d.contains("parent") ? d["parent"].cast<int>() : -1;
    if (d.contains("offset")) j.offset = d["offset"].cast<std::array<double, 3>>();
    if (d.contains("channels")) j.channels = d["channels"].cast<std::vector<std::string>>();
    j.has_end_site = d.contains("has_end_site") && d["has_end_site"].cast<bool>();
    if (d.contains("end_offset")) j.end_offset = d["end_offset"].cast<std::array<double, 3>>();
    return j;
}

tfwarp::Motion from_joints(const py::list& joints, double rate, const FloatArray& channels) {
    std::vector<tfwarp::Joint> js;
    for (const py::handle& j : joints) js.push_back(joint_of(j.cast<py::dict>()));
    return tfwarp::Motion::from_joints(std::move(js), rate, planar_of(channels));
}

tfwarp::Motion stretch_motion(const tfwarp::Motion& motion, OptDouble factor, OptDouble duration,
                              OptLong length, std::optional<py::object> time_map, const std::string& root,
                              const std::string& feet, const std::string& method, OptLong window,
                              std::optional<unsigned> threads) {
    const tfwarp::StretchTarget target = target_of(factor, duration, length, time_map);
    const tfwarp::MotionOptions options = options_of(root, feet, method, window, threads);
    py::gil_scoped_release unlocked;
    return tfwarp::stretch_motion(motion, target, options);
}

tfwarp::Motion loop_motion(const tfwarp::Motion& motion, long long cycles, const std::string& root,
                           const std::string& feet, OptLong window, std::optional<unsigned> threads) {
    if (cycles < 1) throw py::value_error("--cycles " + std::to_string(cycles) + " must be at least 1");
    const tfwarp::MotionOptions options = options_of(root, feet, "lct", window, threads);
    py::gil_scoped_release unlocked;
    return tfwarp::loop_motion(motion, static_cast<std::size_t>(cycles), options);
}

py::dict motion_cycle(const tfwarp::Motion& motion, OptDouble min_seconds, OptDouble max_seconds) {
    tfwarp::MotionCycle c;
    {
        py::gil_scoped_release unlocked;
        c = tfwarp::find_motion_cycle(motion, {min_seconds.value_or(0.0), max_seconds.value_or(0.0)});
    }
    py::list groups;
    for (const tfwarp::GroupCycle& g : c.groups)
        groups.append(py::dict(py::arg("name") = g.name, py::arg("found") = g.cycle.found,
                               py::arg("cycle_frames") = g.cycle.frames,
                               py::arg("cycle_seconds") = g.cycle.seconds,
                               py::arg("confidence") = g.cycle.confidence));
    return py::dict(py::arg("found") = c.cycle.found, py::arg("cycle_frames") = c.cycle.frames,
                    py::arg("cycle_seconds") = c.cycle.seconds, py::arg("confidence") = c.cycle.confidence,
                    py::arg("driving_group") = c.driving_group, py::arg("groups") = groups);
}

}  // namespace

void bind_motion(py::module_& m) {
    py::class_<tfwarp::Motion>(m, "Motion", "A BVH skeleton (or CSV curves) and its channels.")
        .def_static("from_joints", &from_joints, py::arg("joints"), py::arg("rate"), py::arg("channels"))
        .def_property_readonly("is_bvh", &tfwarp::Motion::is_bvh)
        .def_property_readonly("rate", &tfwarp::Motion::rate)
        .def_property_readonly("frames", &tfwarp::Motion::frames)
        .def_property_readonly("channel_names", &tfwarp::Motion::channel_names)
        .def_property_readonly("joints",
                               [](const tfwarp::Motion& mo) {
                                   py::list out;
                                   for (const tfwarp::Joint& j : mo.joints()) out.append(joint_dict(j));
                                   return out;
                               })
        .def_property(
            "channels", [](const tfwarp::Motion& mo) { return array_of(mo.channels(), false); },
            [](tfwarp::Motion& mo, const FloatArray& a) {
                if (a.ndim() != 2) throw py::value_error("channels must be a 2-D array (frames x channels)");
                mo.set_channels(planar_of(a));
            })
        .def("copy", [](const tfwarp::Motion& mo) { return tfwarp::Motion(mo); })
        .def("__repr__", [](const tfwarp::Motion& mo) {
            return "<tfwarp.Motion " + std::string(mo.is_bvh() ? "BVH" : "CSV") + ", " +
                   std::to_string(mo.frames()) + " frames at " + std::to_string(mo.rate()) + " fps, " +
                   std::to_string(mo.channel_count()) + " channels>";
        });
    const auto read = [](const std::filesystem::path& path) { return tfwarp::Motion::read(path.string()); };
    const auto write = [](const tfwarp::Motion& mo, const std::filesystem::path& path) {
        mo.write(path.string());
    };
    m.def("read_motion", read, py::arg("path"), "Read a BVH or CSV motion file.");
    m.def("read_bvh", read, py::arg("path"), "Read a BVH file.");
    m.def("write_motion", write, py::arg("motion"), py::arg("path"),
          "Write the motion atomically in its format.");
    m.def("write_bvh", write, py::arg("motion"), py::arg("path"),
          "Write the motion atomically in its format.");
    m.def(
        "stretch_motion", &stretch_motion, py::arg("motion"), py::kw_only(), py::arg("factor") = py::none(),
        py::arg("duration") = py::none(), py::arg("length") = py::none(), py::arg("time_map") = py::none(),
        py::arg("root") = "travel", py::arg("feet") = "lock", py::arg("method") = "lct",
        py::arg("window") = py::none(), py::arg("threads") = py::none(),
        "The motion at exactly the requested length by whole cycles (method='resample': plain resampling).");
    m.def("loop_motion", &loop_motion, py::arg("motion"), py::kw_only(), py::arg("cycles"),
          py::arg("root") = "travel", py::arg("feet") = "lock", py::arg("window") = py::none(),
          py::arg("threads") = py::none(), "A seamless loop of `cycles` whole cycles.");
    m.def("motion_cycle", &motion_cycle, py::arg("motion"), py::kw_only(),
          py::arg("min_seconds") = py::none(), py::arg("max_seconds") = py::none());
}

}  // namespace tfwarp_python
