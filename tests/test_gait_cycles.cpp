// Cycles per joint group that a walking body can have (motion/gait_cycles.hpp): arms at the gait
// cycle, the spine and head at it or at half of it; the window set by the most confident of the
// legs that agree, and the report says which group set it and why.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "cli_run.hpp"
#include "shared_data.hpp"

using tfwarp_test::Run;
using tfwarp_test::tfwarp;

namespace {

bool near(double frames, double period) { return std::abs(frames - period) <= 0.08 * period; }

// Checks one file's `cycle --json`: every group found is at a period its body part moves at.
void check_plausible(const std::string& path) {
    const Run r = tfwarp({"cycle", path, "--json"});
    INFO(path << "\n" << r.out << r.err);
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    REQUIRE(j["found"].get<bool>());
    const double gait = j["cycle_frames"].get<double>();
    CHECK(!j["driving_reason"].get<std::string>().empty());
    double best_leg = 0.0, driving_confidence = -1.0;
    for (const auto& g : j["groups"]) {
        const std::string name = g["name"].get<std::string>();
        INFO(name);
        if (!g["found"].get<bool>()) continue;
        const double frames = g["cycle_frames"].get<double>();
        if (name.find("leg") != std::string::npos) {
            if (near(frames, gait)) best_leg = std::max(best_leg, g["confidence"].get<double>());
        } else if (name.find("arm") != std::string::npos) {
            CHECK(near(frames, gait));
        } else {
            CHECK((near(frames, gait) || near(frames, gait / 2)));
        }
        if (name == j["driving_group"].get<std::string>()) driving_confidence = g["confidence"].get<double>();
    }
    CHECK(driving_confidence == best_leg);
}

}  // namespace

TEST_CASE("media/walk.bvh: arms at the gait cycle, the spine at it or half, the surest leg drives",
          "[gait_cycles]") {
    check_plausible(TFWARP_SOURCE_DIR "/media/walk.bvh");
    const Run r = tfwarp({"cycle", TFWARP_SOURCE_DIR "/media/walk.bvh"});
    REQUIRE(r.status == 0);
    CHECK(tfwarp_test::contains(r.out, "from the left_leg group (the most confident leg"));
}

TEST_CASE("real walks report group cycles a walking body has", "[gait_cycles]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const std::string f :
         {"bandai1_walk_normal_001.bvh", "bandai1_walk_active_001.bvh", "bandai2_walk_normal_001.bvh"})
        check_plausible(dir + "/" + f);
}
