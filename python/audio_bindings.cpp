// tfwarp.stretch, tfwarp.StreamStretcher, tfwarp.cycle and tfwarp.align: keywords named as the
// command's options, the GIL released while the engine works.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "tfwarp/align.hpp"
#include "tfwarp/cycle.hpp"
#include "tfwarp/stream_stretcher.hpp"

namespace tfwarp_python {
namespace {

using OptDouble = std::optional<double>;
using OptLong = std::optional<long long>;
using OptObject = std::optional<py::object>;

tfwarp::StretchOptions options_of(std::optional<long long> window, std::optional<unsigned> threads) {
    if (window && *window < 0) throw py::value_error("--window " + std::to_string(*window) + " must be >= 0");
    tfwarp::StretchOptions o;
    o.window = window ? static_cast<std::size_t>(*window) : 0;
    o.threads = threads.value_or(1);
    return o;
}

py::array_t<float> stretch(const FloatArray& samples, double rate, OptDouble factor, OptDouble duration,
                           OptLong length, OptObject time_map, OptLong window,
                           std::optional<unsigned> threads) {
    const tfwarp::StretchTarget target = target_of(factor, duration, length, time_map);
    const tfwarp::StretchOptions options = options_of(window, threads);
    tfwarp::Audio in{rate, planar_of(samples)};
    tfwarp::Audio out;
    {
        py::gil_scoped_release unlocked;
        out = tfwarp::stretch(in, target, options);
    }
    // The command's warning line, as a Python warning a notebook shows once.
    const std::string warning = tfwarp::quality_warning(in.frames(), in.rate, target);
    if (!warning.empty()) PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1);
    return array_of(out.channels, samples.ndim() == 1);
}

py::dict cycle(const FloatArray& samples, double rate, OptDouble min_seconds, OptDouble max_seconds) {
    tfwarp::CycleSearch search{min_seconds.value_or(0.0), max_seconds.value_or(0.0)};
    const tfwarp::Audio in{rate, planar_of(samples)};
    tfwarp::Cycle c;
    {
        py::gil_scoped_release unlocked;
        c = tfwarp::find_cycle(in, search);
    }
    py::dict out(py::arg("found") = c.found, py::arg("cycle_samples") = c.frames,
                 py::arg("cycle_seconds") = c.seconds, py::arg("confidence") = c.confidence);
    // As `tfwarp cycle --json`: the stronger repetition beyond the searched range, when there is one.
    if (c.beyond_seconds > 0) {
        out["beyond_seconds"] = c.beyond_seconds;
        out["beyond_confidence"] = c.beyond_confidence;
    }
    return out;
}

py::dict align(const FloatArray& guide, const FloatArray& dub, double rate, OptDouble max_shift,
               OptDouble max_rate, OptDouble dub_rate, std::vector<std::pair<double, double>> protect) {
    const tfwarp::Audio g{rate, planar_of(guide)};
    const tfwarp::Audio d{dub_rate.value_or(rate), planar_of(dub)};
    tfwarp::AlignOptions options;
    if (max_shift) options.max_shift = *max_shift;
    if (max_rate) options.max_rate = *max_rate;
    options.protect = std::move(protect);
    std::optional<tfwarp::Alignment> al;
    {
        py::gil_scoped_release unlocked;
        al = tfwarp::align(g, d, options);
    }
    py::list segments;
    for (const tfwarp::AlignSegment& s : al->segments)
        segments.append(py::dict(py::arg("dub_begin") = s.dub_begin, py::arg("dub_end") = s.dub_end,
                                 py::arg("guide_begin") = s.guide_begin, py::arg("guide_end") = s.guide_end,
                                 py::arg("confidence") = s.confidence,
                                 py::arg("speech_fraction") = s.speech_fraction,
                                 py::arg("offset_ms") = s.offset_ms, py::arg("residual_ms") = s.residual_ms,
                                 py::arg("entry_rate") = s.entry_rate, py::arg("poor") = s.poor,
                                 py::arg("reason") = s.poor_reason));
    return py::dict(py::arg("map") = array_of(al->map.points()), py::arg("confidence") = al->confidence,
                    py::arg("segments") = segments);
}

std::unique_ptr<tfwarp::StreamStretcher> make_stream(std::size_t channels, double rate, OptLong input_frames,
                                                     OptDouble factor, OptDouble duration, OptLong length,
                                                     OptObject time_map, OptLong window,
                                                     std::optional<unsigned> threads) {
    const tfwarp::StretchOptions options = options_of(window, threads);
    if (!input_frames) {
        if (!factor || duration || length || (time_map && !time_map->is_none()))
            throw py::value_error(
                "the length of a stream is not known in advance: use factor (or give input_frames)");
        return std::make_unique<tfwarp::StreamStretcher>(channels, rate, *factor, options);
    }
    if (*input_frames <= 0) throw py::value_error("input_frames must be > 0");
    return std::make_unique<tfwarp::StreamStretcher>(channels, rate, static_cast<std::size_t>(*input_frames),
                                                     target_of(factor, duration, length, time_map), options);
}

void push(tfwarp::StreamStretcher& s, const FloatArray& block) {
    const std::vector<std::vector<float>> planar = planar_of(block);
    if (planar.size() != s.channels())
        throw py::value_error("the block has " + std::to_string(planar.size()) + " channels, the stream " +
                              std::to_string(s.channels()));
    std::vector<const float*> pointers;
    for (const std::vector<float>& ch : planar) pointers.push_back(ch.data());
    py::gil_scoped_release unlocked;
    s.push(pointers.data(), planar.front().size());
}

py::array_t<float> pull(tfwarp::StreamStretcher& s) {
    std::vector<std::vector<float>> out(s.channels());
    {
        py::gil_scoped_release unlocked;
        s.pull(out);
    }
    return array_of(out, false);
}

}  // namespace

void bind_audio(py::module_& m) {
    m.def("stretch", &stretch, py::arg("samples"), py::arg("rate"), py::kw_only(),
          py::arg("factor") = py::none(), py::arg("duration") = py::none(), py::arg("length") = py::none(),
          py::arg("time_map") = py::none(), py::arg("window") = py::none(), py::arg("threads") = py::none(),
          "Stretch samples (frames, or frames x channels) to exactly the requested length; float32 out.");
    m.def("cycle", &cycle, py::arg("samples"), py::arg("rate"), py::kw_only(),
          py::arg("min_seconds") = py::none(), py::arg("max_seconds") = py::none(),
          "The fundamental cycle (pitch period) of the channels' mix.");
    m.def("align", &align, py::arg("guide"), py::arg("dub"), py::arg("rate"), py::kw_only(),
          py::arg("max_shift") = py::none(), py::arg("max_rate") = py::none(),
          py::arg("dub_rate") = py::none(), py::arg("protect") = std::vector<std::pair<double, double>>{},
          "Align dub to guide: the map as rows (dub_s, guide_s), its confidence and segments.");
    py::class_<tfwarp::StreamStretcher>(m, "StreamStretcher",
                                        "Push blocks (frames x channels), pull the output as it is ready.")
        .def(py::init(&make_stream), py::arg("channels"), py::arg("rate"), py::kw_only(),
             py::arg("input_frames") = py::none(), py::arg("factor") = py::none(),
             py::arg("duration") = py::none(), py::arg("length") = py::none(),
             py::arg("time_map") = py::none(), py::arg("window") = py::none(),
             py::arg("threads") = py::none())
        .def("push", &push, py::arg("block"), "Append a block: frames, or frames x channels.")
        .def("finish",
             [](tfwarp::StreamStretcher& s) {
                 py::gil_scoped_release unlocked;
                 s.finish();
             })
        .def("pull", &pull, "The output ready so far, frames x channels float32.")
        .def_property_readonly("output_length", &tfwarp::StreamStretcher::output_length)
        .def_property_readonly("input_frames", &tfwarp::StreamStretcher::input_frames)
        .def_property_readonly("output_frames", &tfwarp::StreamStretcher::output_frames);
}

}  // namespace tfwarp_python
