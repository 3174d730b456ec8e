#include "warp/markers.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "warp/error.hpp"

namespace warp {

namespace {

std::string num(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

std::string where(const Marker& m, std::size_t index) {
    return m.line ? "line " + std::to_string(m.line) : "marker " + std::to_string(index + 1);
}

// Times within this much of each other count as the same instant (printing rounds).
constexpr double kSame = 1e-9;

}  // namespace

TimeMap time_map_from_markers(const std::vector<Marker>& markers, double in_seconds, double ref_seconds,
                              const MarkerLimits& limits) {
    if (!(in_seconds > 0) || !std::isfinite(in_seconds)) throw Error("the input is empty");
    if (!(ref_seconds > 0) || !std::isfinite(ref_seconds)) throw Error("the reference is empty");
    const std::string rate_range = num(limits.min_rate) + " .. " + num(limits.max_rate);

    struct Knot {
        double in, ref;
        std::string name;
    };
    std::vector<Knot> knots{{0.0, 0.0, "the start"}};
    bool seen_end = false;
    for (std::size_t k = 0; k < markers.size(); ++k) {
        const Marker& m = markers[k];
        const std::string w = where(m, k);
        if (!std::isfinite(m.in_seconds) || !std::isfinite(m.ref_seconds))
            throw Error(w + ": marker times must be finite numbers");
        if (m.in_seconds < 0 || m.ref_seconds < 0) throw Error(w + ": marker times must not be negative");
        if (m.in_seconds > in_seconds + kSame)
            throw Error(w + ": " + num(m.in_seconds) + " s lies past the end of the input (" +
                        num(in_seconds) + " s)");
        if (m.ref_seconds > ref_seconds + kSame)
            throw Error(w + ": " + num(m.ref_seconds) + " s lies past the end of the reference (" +
                        num(ref_seconds) + " s)");
        const bool at_start = m.in_seconds <= kSame && m.ref_seconds <= kSame;
        const bool at_end = m.in_seconds >= in_seconds - kSame && m.ref_seconds >= ref_seconds - kSame;
        if (seen_end)
            throw Error(w + ": (" + num(m.in_seconds) + ", " + num(m.ref_seconds) +
                        ") is out of order: it comes after a marker at the end");
        if (at_start && knots.size() == 1) continue;  // the pin says the same
        if (at_end) {
            seen_end = true;
            continue;
        }
        if (m.in_seconds <= kSame || m.ref_seconds <= kSame)
            throw Error(w + ": (" + num(m.in_seconds) + ", " + num(m.ref_seconds) +
                        ") conflicts with the start, which is pinned at (0, 0)");
        if (m.in_seconds >= in_seconds - kSame || m.ref_seconds >= ref_seconds - kSame)
            throw Error(w + ": (" + num(m.in_seconds) + ", " + num(m.ref_seconds) +
                        ") conflicts with the end, which is pinned at (" + num(in_seconds) + ", " +
                        num(ref_seconds) + ")");
        const Knot& prev = knots.back();
        if (m.in_seconds <= prev.in || m.ref_seconds <= prev.ref)
            throw Error(w + ": (" + num(m.in_seconds) + ", " + num(m.ref_seconds) +
                        ") is out of order: it must come after " + prev.name + " (" + num(prev.in) + ", " +
                        num(prev.ref) + ") in both times");
        knots.push_back({m.in_seconds, m.ref_seconds, w});
    }
    knots.push_back({in_seconds, ref_seconds, "the end"});

    for (std::size_t k = 1; k < knots.size(); ++k) {
        const Knot& a = knots[k - 1];
        const Knot& b = knots[k];
        const double rate = (b.ref - a.ref) / (b.in - a.in);
        if (rate < limits.min_rate || rate > limits.max_rate) {
            const std::string who = (k == knots.size() - 1) ? a.name : b.name;
            const std::string other = (k == knots.size() - 1) ? b.name : a.name;
            throw Error(who + ": too close to " + other + " for the allowed rate: " + num(b.in - a.in) +
                        " s of input would become " + num(b.ref - a.ref) + " s (rate " + num(rate) +
                        ", allowed " + rate_range + ")");
        }
    }
    std::vector<TimePoint> points;
    for (const Knot& k : knots) points.push_back({k.in, k.ref});
    return TimeMap::from_points(points, in_seconds, ref_seconds);
}

}  // namespace warp
