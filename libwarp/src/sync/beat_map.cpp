#include "warp/beat_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace warp {

namespace {

double median_spacing(const std::vector<double>& t) {
    std::vector<double> d;
    for (std::size_t k = 1; k < t.size(); ++k) d.push_back(t[k] - t[k - 1]);
    if (d.empty()) return 0.0;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    return d[d.size() / 2];
}

}  // namespace

BeatMap plan_beat_map(const std::vector<double>& footfalls, const std::vector<double>& beat_times,
                      double input_seconds, double output_seconds, double base_rate,
                      const BeatMapParams& params) {
    BeatMap out;
    const double fit_end = output_seconds > 0 ? output_seconds : base_rate * input_seconds;
    out.map = TimeMap::from_durations(input_seconds, fit_end);
    std::vector<double> steps_in;
    for (double t : footfalls)
        if (t > 0 && t < input_seconds) steps_in.push_back(t);
    std::vector<double> beats;
    for (double t : beat_times)
        if (t > 0 && t < fit_end) beats.push_back(t);
    if (steps_in.size() < 2) {
        out.why = "the motion has fewer than two footfalls";
        return out;
    }
    if (beats.size() < 2) {
        out.why = "the soundtrack has fewer than two beats";
        return out;
    }
    out.step_seconds = median_spacing(steps_in);
    out.beat_seconds = median_spacing(beats);
    const double lo = base_rate / params.max_pace, hi = base_rate * params.max_pace;
    auto in_range = [&](double r) { return r >= lo * (1 - 1e-9) && r <= hi * (1 + 1e-9); };

    double best = std::numeric_limits<double>::infinity();
    for (const auto& [s, b] : {std::pair{1, 1}, std::pair{2, 1}, std::pair{1, 2}}) {
        const double pace = b * out.beat_seconds / (s * out.step_seconds);
        const double dev = std::abs(std::log(pace / base_rate));
        if (dev < best) {
            best = dev;
            out.steps = s;
            out.beats = b;
            out.pace = pace;
        }
    }
    if (!in_range(out.pace)) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "steps every %.3f s against beats every %.3f s would change the pace by "
                      "%.2fx, beyond the allowed %.2fx",
                      out.step_seconds, out.beat_seconds, out.pace / base_rate, params.max_pace);
        out.why = buf;
        return out;
    }

    // Every start (one of the first footfalls on any beat the head's pace allows) is tried; the
    // chain that anchors the most footfalls wins, then the one whose pace strays least.
    std::vector<TimePoint> anchors;
    double end = 0.0;
    double best_dev = std::numeric_limits<double>::infinity();
    for (std::size_t i0 = 0; i0 < std::min(params.max_lead_steps, steps_in.size()); ++i0)
        for (std::size_t j0 = 0; j0 < beats.size(); ++j0) {
            if (!in_range(beats[j0] / steps_in[i0])) continue;
            std::vector<TimePoint> chain{{steps_in[i0], beats[j0]}};
            for (std::size_t i = i0 + out.steps, j = j0 + out.beats; i < steps_in.size() && j < beats.size();
                 i += out.steps, j += out.beats) {
                const TimePoint& p = chain.back();
                if (!in_range((beats[j] - p.output_seconds) / (steps_in[i] - p.input_seconds))) break;
                chain.push_back({steps_in[i], beats[j]});
            }
            double e = 0.0;
            if (output_seconds > 0) {
                // The tail to the pinned end must keep within the range too.
                auto tail_rate = [&] {
                    return (output_seconds - chain.back().output_seconds) /
                           (input_seconds - chain.back().input_seconds);
                };
                while (chain.size() > 1 && !in_range(tail_rate())) chain.pop_back();
                if (!in_range(tail_rate())) continue;
                e = output_seconds;
            } else {
                const std::size_t k = chain.size();
                const double last_rate = k > 1 ? (chain[k - 1].output_seconds - chain[k - 2].output_seconds) /
                                                     (chain[k - 1].input_seconds - chain[k - 2].input_seconds)
                                               : out.pace;
                e = chain.back().output_seconds + last_rate * (input_seconds - chain.back().input_seconds);
            }
            double dev = 0.0;
            TimePoint prev{0.0, 0.0};
            for (const TimePoint& p : chain) {
                dev = std::max(dev, std::abs(std::log((p.output_seconds - prev.output_seconds) /
                                                      (p.input_seconds - prev.input_seconds) / out.pace)));
                prev = p;
            }
            dev = std::max(dev, std::abs(std::log((e - prev.output_seconds) /
                                                  (input_seconds - prev.input_seconds) / out.pace)));
            const bool better =
                chain.size() > anchors.size() || (chain.size() == anchors.size() && dev < best_dev);
            if (better) {
                anchors = chain;
                best_dev = dev;
                end = e;
            }
        }
    if (anchors.empty()) {
        out.why = output_seconds > 0
                      ? "no placement of the footfalls on the beats meets the soundtrack's start and "
                        "end within the pace range"
                      : "no beat near the first footfalls fits the pace range from the start";
        return out;
    }
    out.anchors = anchors;
    out.map = TimeMap::from_points(anchors, input_seconds, end);
    out.placed = true;
    return out;
}

double mean_offset_to_beats(const std::vector<double>& times, const std::vector<double>& beat_times,
                            bool subdivide) {
    std::vector<double> grid = beat_times;
    if (subdivide)
        for (std::size_t k = 1; k < beat_times.size(); ++k)
            grid.push_back(0.5 * (beat_times[k - 1] + beat_times[k]));
    std::sort(grid.begin(), grid.end());
    if (grid.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    const double half = 0.5 * median_spacing(grid);
    double sum = 0.0;
    std::size_t n = 0;
    for (double t : times) {
        if (t < grid.front() - half || t > grid.back() + half) continue;
        const auto it = std::lower_bound(grid.begin(), grid.end(), t);
        double d = std::numeric_limits<double>::infinity();
        if (it != grid.end()) d = *it - t;
        if (it != grid.begin()) d = std::min(d, t - *(it - 1));
        sum += d;
        ++n;
    }
    return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace warp
