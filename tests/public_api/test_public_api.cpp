// The installed interface as a program sees it: only <tfwarp/...> headers and libtfwarp.so
// (this binary links nothing of the engine itself).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <tfwarp/tfwarp.hpp>

#include "temp_dir.hpp"

namespace {

tfwarp::Audio chirp(std::size_t channels, double seconds, double rate = 22050.0) {
    tfwarp::Audio a{rate, std::vector<std::vector<float>>(channels)};
    const auto n = static_cast<std::size_t>(seconds * rate);
    for (std::size_t c = 0; c < channels; ++c)
        for (std::size_t i = 0; i < n; ++i) {
            const double t = static_cast<double>(i) / rate;
            a.channels[c].push_back(
                static_cast<float>(0.4 * std::sin(2 * M_PI * (150 + 40 * t + 10 * c) * t)));
        }
    return a;
}

}  // namespace

TEST_CASE("a stream of known length pushed in odd blocks gives stretch's samples for a time map") {
    const tfwarp::Audio in = chirp(2, 8.0);
    const auto target = tfwarp::StretchTarget::by_time_map({{2.0, 3.0}, {6.0, 6.5}, {8.0, 9.0}});
    const tfwarp::Audio whole = tfwarp::stretch(in, target);
    REQUIRE(whole.frames() == tfwarp::stretched_length(in.frames(), in.rate, target));

    tfwarp::StreamStretcher s(2, in.rate, in.frames(), target);
    std::vector<std::vector<float>> out;
    for (std::size_t at = 0; at < in.frames(); at += 7919) {
        const std::size_t n = std::min<std::size_t>(7919, in.frames() - at);
        const float* planar[2] = {in.channels[0].data() + at, in.channels[1].data() + at};
        s.push(planar, n);
        s.pull(out);
    }
    s.finish();
    s.pull(out);
    CHECK(s.output_length() == whole.frames());
    CHECK(out == whole.channels);
}

TEST_CASE("refused requests throw tfwarp::Error with the command's message") {
    const tfwarp::Audio in = chirp(1, 1.0);
    CHECK_THROWS_WITH(tfwarp::stretch(in, tfwarp::StretchTarget{}),
                      Catch::Contains("give exactly one of --factor"));
    CHECK_THROWS_AS(tfwarp::stretch(tfwarp::Audio{}, tfwarp::StretchTarget::by_factor(2)), tfwarp::Error);
    CHECK_THROWS_WITH(tfwarp::StreamStretcher(1, in.rate, 25.0),
                      Catch::Contains("outside the audio range 0.05 .. 20"));
    CHECK_NOTHROW(tfwarp::StreamStretcher(1, in.rate, 5.0));  // accepted, as the command accepts it
    CHECK_THAT(tfwarp::quality_warning(in.frames(), in.rate, tfwarp::StretchTarget::by_factor(5.0)),
               Catch::StartsWith("--factor 5 lies outside 0.25 .. 4"));
    CHECK(tfwarp::quality_warning(in.frames(), in.rate, tfwarp::StretchTarget::by_factor(1.5)).empty());
    CHECK_THROWS_WITH(tfwarp::Motion::from_joints({{"Hips", -1, {}, {"Wrotation"}}}, 30.0, {{0.0f}}),
                      Catch::Contains("Hips: unknown channel Wrotation"));
    CHECK_THROWS_WITH(tfwarp::Motion::from_joints({{"Hips", 0, {}, {"Xrotation"}}}, 30.0, {{0.0f}}),
                      Catch::Contains("parent"));
    CHECK_THROWS_AS(tfwarp::Motion::read("/nonexistent/walk.bvh"), tfwarp::FileError);
}

TEST_CASE("audio files written and read block by block keep 24-bit samples, unfinished leave nothing") {
    const tfwarp_test::TempDir dir;
    tfwarp::Audio in = chirp(2, 0.5);
    for (auto& ch : in.channels)
        for (float& v : ch) v = std::round(v * 8388608.0f) / 8388608.0f;
    const int pcm24 = 0x010000 | 0x0003;  // WAV, 24-bit PCM
    {
        tfwarp::AudioFileWriter w(dir.file("a.wav"), 2, in.rate, pcm24);
        w.write(in.channels, 0, 1000);
        w.write(in.channels, 1000, in.frames() - 1000);
        CHECK(w.finish() == 0);
    }
    tfwarp::AudioFileReader r(dir.file("a.wav"));
    CHECK(r.info().format_name == "WAV, 24-bit PCM");
    std::vector<std::vector<float>> back;
    while (r.read(back, 777) > 0) {}
    CHECK(back == in.channels);
    { tfwarp::AudioFileWriter unfinished(dir.file("b.wav"), 2, in.rate); }
    CHECK_FALSE(std::filesystem::exists(dir.file("b.wav")));
}

TEST_CASE("a motion built from joints loops into whole cycles of the one it has") {
    // A two-joint swing with a 20-frame cycle, 100 frames at 30 fps.
    std::vector<std::vector<float>> ch(6 + 3, std::vector<float>(100, 0.0f));
    for (std::size_t f = 0; f < 100; ++f) {
        ch[0][f] = 0.05f * static_cast<float>(f);  // root travel along X
        ch[1][f] = 90.0f;
        ch[6][f] = 30.0f * static_cast<float>(std::sin(2 * M_PI * static_cast<double>(f) / 20.0));
    }
    const std::vector<tfwarp::Joint> joints = {
        {"Hips",
         -1,
         {0, 90, 0},
         {"Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"}},
        {"Leg", 0, {0, -45, 0}, {"Zrotation", "Xrotation", "Yrotation"}, true, {0, -45, 0}}};
    const tfwarp::Motion m = tfwarp::Motion::from_joints(joints, 30.0, ch);
    CHECK(m.channel_names().at(6) == "Leg.Zrotation");
    const tfwarp::MotionCycle c = tfwarp::find_motion_cycle(m);
    REQUIRE(c.cycle.found);
    // The swing repeats every 20 frames (the detector may take a half of it as the step).
    const double cycles_in_20 = 20.0 / c.cycle.frames;
    CHECK(std::abs(cycles_in_20 - std::round(cycles_in_20)) < 0.05);
    const tfwarp::Motion loop = tfwarp::loop_motion(m, 3);
    CHECK(std::abs(static_cast<double>(loop.frames()) - 3 * c.cycle.frames) <= 1.0);
    CHECK_THROWS_AS(tfwarp::loop_motion(m, 0), tfwarp::Error);
}
