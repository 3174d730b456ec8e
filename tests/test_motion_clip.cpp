// Motion streams (av/motion_clip.hpp): BVH read straight into float channels and written back
// block by block from them, with the same values and text as the whole-file paths.
#include "av/bvh.hpp"
#include "av/error.hpp"
#include "av/motion_clip.hpp"
#include "av/text_file.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

}  // namespace

TEST_CASE("read_motion's float channels are the floats of parse_bvh's doubles, for every real file",
          "[motion_clip]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    std::size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".bvh") continue;
        const std::string path = entry.path().string();
        INFO(path);
        const av::MotionClip m = av::read_motion(path);
        const av::Bvh b = av::read_bvh(path);
        REQUIRE(m.raw.channel_count() == b.channel_count);
        REQUIRE(m.raw.frames() == b.frames());
        CHECK(m.raw.rate == 1.0 / b.frame_time);
        CHECK(m.bvh.values.empty());
        CHECK(m.bvh.joints.size() == b.joints.size());
        bool same = true;
        for (std::size_t t = 0; t < b.frames(); ++t)
            for (std::size_t c = 0; c < b.channel_count; ++c)
                same = same && m.raw.channels[c][t] == static_cast<float>(b.value(t, c));
        CHECK(same);
        ++files;
    }
    CHECK(files >= 8);
}

TEST_CASE("a BVH motion written block by block is format_motion's text and reads back as the same floats",
          "[motion_clip]") {
    const tfwarp_test::TempDir tmp;
    const std::string path = std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh";
    // Without the input's precision: every value as the shortest text of its float.
    av::MotionClip m = av::read_motion(path);
    m.decimals.clear();
    // Longer than many write blocks, with values of every kind: angles, tiny and large
    // numbers, negative zero, exact integers.
    warp::Track raw = warp::make_track(m.raw.channel_count(), 5000, m.raw.rate);
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> u(-400.0f, 400.0f);
    for (std::size_t c = 0; c < raw.channel_count(); ++c)
        for (std::size_t t = 0; t < raw.frames(); ++t) {
            float v = u(rng);
            if (t % 7 == 0) v *= 1e-6f;
            if (t % 11 == 0) v = std::round(v);
            if (t % 13 == 0) v = -0.0f;
            if (t % 17 == 0) v *= 1e5f;
            raw.channels[c][t] = v;
        }
    const std::string text = av::format_motion(m, raw);
    av::write_motion(tmp.file("out.bvh"), m, raw);
    CHECK(av::read_text_file(tmp.file("out.bvh")) == text);

    const av::MotionClip back = av::read_motion(tmp.file("out.bvh"));
    REQUIRE(back.raw.channel_count() == raw.channel_count());
    REQUIRE(back.raw.frames() == raw.frames());
    for (std::size_t c = 0; c < raw.channel_count(); ++c)
        CHECK(same_floats(back.raw.channels[c], raw.channels[c]));
    // The hierarchy is the input's.
    const av::Bvh in = av::read_bvh(path), out = av::read_bvh(tmp.file("out.bvh"));
    CHECK(out.joints.size() == in.joints.size());
    CHECK(out.frame_time == in.frame_time);
    CHECK(av::format_bvh_header(out, 3) == av::format_bvh_header(in, 3));
}

TEST_CASE(
    "a BVH motion is written at its input's precision plus one decimal, and read back within half its last "
    "digit",
    "[motion_clip]") {
    const tfwarp_test::TempDir tmp;
    const std::string path = std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh";
    const av::MotionClip m = av::read_motion(path);
    REQUIRE(m.decimals.size() == m.raw.channel_count());
    // A joint's rotation channels share their precision.
    for (const warp::JointChannels& j : m.skeleton.joints)
        if (j.rotation_columns[0] >= 0 && j.rotation_columns[1] >= 0)
            CHECK(m.decimals[j.rotation_columns[0]] == m.decimals[j.rotation_columns[1]]);
    warp::Track raw = warp::make_track(m.raw.channel_count(), 3000, m.raw.rate);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-400.0f, 400.0f);
    for (std::size_t c = 0; c < raw.channel_count(); ++c)
        for (std::size_t t = 0; t < raw.frames(); ++t)
            raw.channels[c][t] = t % 9 == 0 ? u(rng) * 1e-6f : u(rng);
    const std::string text = av::format_motion(m, raw);
    av::write_motion(tmp.file("out.bvh"), m, raw, 2);
    CHECK(av::read_text_file(tmp.file("out.bvh")) == text);
    const av::MotionClip back = av::read_motion(tmp.file("out.bvh"));
    REQUIRE(back.raw.frames() == raw.frames());
    std::size_t far = 0;
    for (std::size_t c = 0; c < raw.channel_count(); ++c) {
        const int d = m.decimals[c] + av::kExtraDecimals;
        REQUIRE(d <= 8);
        CHECK(back.decimals[c] <= d);
        for (std::size_t t = 0; t < raw.frames(); ++t) {
            const double v = raw.channels[c][t], b = back.raw.channels[c][t];
            // Half a unit of the last printed digit, and the float the text reads as.
            if (std::fabs(b - v) > 0.5 * std::pow(10.0, -d) + 6e-8 * std::fabs(v)) ++far;
        }
    }
    CHECK(far == 0);
}

TEST_CASE("every real BVH file written back unchanged reads as the same floats", "[motion_clip]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const tfwarp_test::TempDir tmp;
    std::size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".bvh") continue;
        INFO(entry.path().string());
        const av::MotionClip m = av::read_motion(entry.path().string());
        av::write_motion(tmp.file("same.bvh"), m, m.raw, 2);
        const av::MotionClip back = av::read_motion(tmp.file("same.bvh"));
        REQUIRE(back.raw.channel_count() == m.raw.channel_count());
        REQUIRE(back.raw.frames() == m.raw.frames());
        bool same = true;
        for (std::size_t c = 0; c < m.raw.channel_count(); ++c)
            for (std::size_t t = 0; t < m.raw.frames(); ++t)
                same = same && back.raw.channels[c][t] == m.raw.channels[c][t];
        CHECK(same);
        // Not printed finer than needed: at most the input's precision plus the margin.
        for (std::size_t c = 0; c < m.raw.channel_count(); ++c)
            if (m.decimals[c] + av::kExtraDecimals <= 8)
                CHECK(back.decimals[c] <= m.decimals[c] + av::kExtraDecimals);
        ++files;
    }
    CHECK(files >= 8);
}

TEST_CASE("a BVH motion written on several threads is the same text as on one", "[motion_clip]") {
    const tfwarp_test::TempDir tmp;
    const av::MotionClip m = av::read_motion(std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh");
    // Many runs of blocks per thread, the last one partial.
    warp::Track raw = warp::make_track(m.raw.channel_count(), 23457, m.raw.rate);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-200.0f, 200.0f);
    for (auto& ch : raw.channels)
        for (float& v : ch) v = u(rng);
    const std::string text = av::format_motion(m, raw);
    for (unsigned threads : {1u, 2u, 3u}) {
        INFO(threads);
        av::write_motion(tmp.file("out.bvh"), m, raw, threads);
        CHECK(av::read_text_file(tmp.file("out.bvh")) == text);
    }
    // A value that cannot be written stops every thread and leaves no file.
    raw.channels[1][20000] = std::nanf("");
    try {
        av::write_motion(tmp.file("bad.bvh"), m, raw, 2);
        FAIL("no error for a NaN");
    } catch (const av::Error& e) {
        CHECK(std::string(e.what()).find("frame 20000 channel 1") != std::string::npos);
    }
    CHECK(!std::filesystem::exists(tmp.file("bad.bvh")));
}

TEST_CASE("a motion that cannot be written leaves no file and names the frame", "[motion_clip]") {
    const tfwarp_test::TempDir tmp;
    const av::MotionClip m = av::read_motion(std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh");
    warp::Track raw = m.raw;
    raw.channels[2][raw.frames() - 1] = std::nanf("");
    try {
        av::write_motion(tmp.file("out.bvh"), m, raw);
        FAIL("no error for a NaN");
    } catch (const av::Error& e) {
        CHECK(std::string(e.what()).find("frame " + std::to_string(raw.frames() - 1) + " channel 2") !=
              std::string::npos);
    }
    CHECK(tmp.entries().empty());
}
