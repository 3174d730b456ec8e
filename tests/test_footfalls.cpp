// warp::detect_footfalls on real captures: one contact start per foot per gait cycle, the feet
// alternating, so the step interval is half the cycle the legs' joint groups find.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "av/motion_clip.hpp"
#include "shared_data.hpp"
#include "warp/footfalls.hpp"
#include "warp/motion_stretcher.hpp"

namespace {

// The gait cycle in frames: the mean of the leg groups' cycles.
double leg_cycle_frames(const av::MotionClip& m) {
    const warp::MotionStretcher stretcher(m.skeleton, m.raw);
    const warp::MotionCycles cycles = stretcher.find_cycles({});
    double sum = 0.0;
    int legs = 0;
    for (const warp::GroupCycleSummary& g : cycles.groups)
        if (g.found && g.name.find("leg") != std::string::npos) {
            sum += g.frames;
            ++legs;
        }
    return legs > 0 ? sum / legs : 0.0;
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

TEST_CASE("on every shared walk the step interval is half the gait cycle within 2 frames", "[footfalls]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    // steady: every step but the first (from standing) within 3 frames of half the cycle;
    // bvhpython's walk turns on the spot half way, with steps of every length.
    const std::vector<std::pair<std::string, bool>> walks = {{"bandai1_walk_normal_001.bvh", true},
                                                             {"bandai1_walk_active_001.bvh", true},
                                                             {"bandai2_walk_normal_001.bvh", true},
                                                             {"bvhpython_test_freebvh.bvh", false},
                                                             {"games105_walk_forward.bvh", true}};
    for (const auto& walk : walks) {
        const std::string& name = walk.first;
        const bool steady = walk.second;
        INFO(name);
        const av::MotionClip m = av::read_motion(dir + "/" + name);
        const double cycle = leg_cycle_frames(m);
        REQUIRE(cycle > 0.0);
        const warp::Footfalls f = warp::detect_footfalls(m.skeleton, m.raw);
        REQUIRE(f.feet.size() == 2);
        // Two footfalls a cycle: as many as the clip holds half cycles, give or take one.
        const double half_cycles = static_cast<double>(m.raw.frames()) / (0.5 * cycle);
        CHECK(static_cast<double>(f.times.size()) >= std::floor(half_cycles) - 1);
        CHECK(static_cast<double>(f.times.size()) <= std::ceil(half_cycles));
        REQUIRE(f.times.size() >= 2);
        std::vector<double> steps;
        for (std::size_t k = 1; k < f.times.size(); ++k) {
            CHECK(f.foot[k] != f.foot[k - 1]);
            steps.push_back((f.times[k] - f.times[k - 1]) * m.raw.rate);
            if (steady && k > 1) CHECK(std::abs(steps.back() - 0.5 * cycle) < 3.0);
        }
        CHECK(std::abs(median(steps) - 0.5 * cycle) <= 2.0);
    }
}
