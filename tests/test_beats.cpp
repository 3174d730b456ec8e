// sync --beats: beats of a click track at a known tempo, footfalls of the project's walk,
// the beat map's pace limits, and the command moving the walk's footfalls onto the clicks.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "av/audio_file.hpp"
#include "av/motion_clip.hpp"
#include "media_fixtures.hpp"
#include "warp/beat_map.hpp"
#include "warp/beats.hpp"
#include "warp/footfalls.hpp"

using media_fixtures::quote;
using media_fixtures::run;
using media_fixtures::TempDir;

namespace {

// Clicks (10 ms, 2 kHz, decaying) every `period` s from `first` s, in low noise.
warp::Track click_track(double seconds, double period, double first, double rate = 22050) {
    warp::Track t = warp::make_track(1, static_cast<std::size_t>(seconds * rate), rate);
    unsigned seed = 1;
    for (float& v : t.channels[0]) {
        seed = seed * 1664525u + 1013904223u;
        v = 1e-3f * (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f);
    }
    for (double c = first; c < seconds - 0.02; c += period) {
        const auto s0 = static_cast<std::size_t>(std::lround(c * rate));
        for (std::size_t i = 0; i < static_cast<std::size_t>(0.01 * rate); ++i)
            t.channels[0][s0 + i] += static_cast<float>(0.5 * std::exp(-300.0 * i / rate) *
                                                        std::sin(2 * M_PI * 2000.0 * i / rate));
    }
    return t;
}

// A synthetic band at `bpm`: a pitch-falling kick on every beat, noise snare on 2 and 4, an
// off-beat hi-hat, a pad with vibrato and a bass note per bar, in noise. Beats from `first` s.
warp::Track drum_track(double seconds, double bpm, double first, double rate = 22050) {
    warp::Track t = warp::make_track(1, static_cast<std::size_t>(seconds * rate), rate);
    std::vector<float>& x = t.channels[0];
    unsigned seed = 7;
    auto noise = [&seed] {
        seed = seed * 1664525u + 1013904223u;
        return static_cast<double>(seed >> 8) / 16777216.0 - 0.5;
    };
    const double beat = 60.0 / bpm;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double tt = static_cast<double>(i) / rate;
        const double vib = 1 + 0.004 * std::sin(2 * M_PI * 5 * tt);
        const int bar = static_cast<int>(std::floor((tt - first) / (4 * beat))) & 3;
        const double bass_hz[4] = {55.0, 41.2, 49.0, 36.7};
        x[i] = static_cast<float>(
            0.08 * (std::sin(2 * M_PI * 220 * vib * tt) + std::sin(2 * M_PI * 277.2 * vib * tt)) +
            0.12 * std::sin(2 * M_PI * bass_hz[bar] * tt) + 0.02 * noise());
    }
    int n = 0;
    for (double c = first; c < seconds; c += beat, ++n) {
        const auto s0 = static_cast<std::size_t>(std::lround(c * rate));
        for (std::size_t i = 0; i < static_cast<std::size_t>(0.25 * rate) && s0 + i < x.size(); ++i) {
            const double k = static_cast<double>(i) / rate;
            double v =
                0.9 * std::sin(2 * M_PI * (45 * k + 1.8 * (1 - std::exp(-k / 0.03)))) * std::exp(-k / 0.08);
            if (n % 2 == 1)
                v += (1.2 * noise() + 0.2 * std::sin(2 * M_PI * 190 * k)) * std::exp(-k / 0.04) *
                     (k < 0.15 ? 1.0 : 0.0);
            x[s0 + i] += static_cast<float>(v);
        }
        const auto h0 = static_cast<std::size_t>(std::lround((c + 0.5 * beat) * rate));
        for (std::size_t i = 0; i < static_cast<std::size_t>(0.05 * rate) && h0 + i < x.size(); ++i)
            x[h0 + i] +=
                static_cast<float>(0.25 * noise() * std::exp(-static_cast<double>(i) / rate / 0.012));
    }
    for (float& v : x) v *= 0.5f;
    return t;
}

nlohmann::json sync_beats_report(const std::string& music, const TempDir& dir) {
    const std::string out = dir.file("out.bvh"), rep = dir.file("r.json");
    REQUIRE(run(quote(TFWARP_BINARY) + " sync " + quote(std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh") +
                " " + quote(out) + " --to " + quote(music) + " --beats --report " + quote(rep) +
                " >/dev/null") == 0);
    std::ifstream f(rep);
    return nlohmann::json::parse(f);
}

}  // namespace

TEST_CASE("beats of a 120 BPM click track are found at the clicks within 15 ms", "[beats]") {
    const warp::Track t = click_track(8.0, 0.5, 0.3);
    const warp::Beats b = warp::track_beats(t);
    CHECK(b.bpm == Approx(120.0).margin(1.0));
    REQUIRE(b.times.size() >= 14);
    for (double x : b.times) {
        const double k = std::round((x - 0.3) / 0.5);
        CHECK(std::abs(x - (0.3 + 0.5 * k)) < 0.015);
    }
}

TEST_CASE("a 95 BPM click track is not taken for its double or half tempo", "[beats]") {
    const warp::Beats b = warp::track_beats(click_track(10.0, 60.0 / 95.0, 0.1));
    CHECK(b.bpm == Approx(95.0).margin(1.5));
}

TEST_CASE("noise without clicks yields no confident tempo or few beats", "[beats]") {
    warp::Track t = click_track(5.0, 100.0, 10.0);  // no click inside
    const warp::Beats b = warp::track_beats(t);
    CHECK(b.tempo_strength < 0.5);
}

TEST_CASE("footfalls of the project's walk alternate feet at about half its cycle", "[beats]") {
    const av::MotionClip m = av::read_motion(std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh");
    const warp::Footfalls f = warp::detect_footfalls(m.skeleton, m.raw);
    REQUIRE(f.feet.size() == 2);
    REQUIRE(f.times.size() >= 8);
    for (std::size_t k = 1; k < f.times.size(); ++k) {
        CHECK(f.foot[k] != f.foot[k - 1]);
        CHECK(f.times[k] - f.times[k - 1] == Approx(0.527).margin(0.06));  // cycle 1.054 s / 2
    }
}

TEST_CASE(
    "the beat map anchors footfalls on beats and keeps every local pace within range, but a short "
    "hold or cut at the end",
    "[beats]") {
    std::vector<double> steps, beats;
    for (int k = 0; k < 12; ++k) steps.push_back(0.4 + 0.55 * k);
    for (int k = 0; k < 14; ++k) beats.push_back(0.3 + 0.5 * k);
    const warp::BeatMapParams p;
    const warp::BeatMap bm = warp::plan_beat_map(steps, beats, 7.0, 7.0, 1.0, p);
    REQUIRE(bm.placed);
    CHECK(bm.steps == 1);
    CHECK(bm.beats == 1);
    CHECK(bm.anchors.size() >= 8);
    for (const auto& a : bm.anchors)
        CHECK(bm.map.output_of_input(a.input_seconds) == Approx(a.output_seconds).margin(1e-9));
    CHECK(bm.map.output_seconds() == Approx(7.0));
    // Every piece up to the last anchor within the range; after it too, or a slowing to a stop
    // (rates rising from the range's edge, at most half a step's more output than the edge
    // rate gives) or a cut (a millisecond of output) of at most half a step.
    const std::vector<warp::TimePoint>& pts = bm.map.points();
    const double lo = std::min(bm.pace, 1.0) / p.max_local, hi = std::max(bm.pace, 1.0) * p.max_local;
    std::size_t last_anchor = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (std::abs(pts[i].input_seconds - bm.anchors.back().input_seconds) < 1e-12) last_anchor = i;
    REQUIRE(last_anchor > 0);
    auto rate = [&](std::size_t i) {
        return (pts[i].output_seconds - pts[i - 1].output_seconds) /
               (pts[i].input_seconds - pts[i - 1].input_seconds);
    };
    for (std::size_t i = 1; i <= last_anchor; ++i) {
        INFO("piece " << i);
        CHECK(rate(i) >= lo - 1e-9);
        CHECK(rate(i) <= hi + 1e-9);
    }
    const double din = 7.0 - pts[last_anchor].input_seconds, dout = 7.0 - pts[last_anchor].output_seconds;
    if (dout / din > hi + 1e-9) {
        CHECK(dout - hi * din <= 0.5 * bm.step_seconds + 1e-9);
        for (std::size_t i = last_anchor + 2; i < pts.size(); ++i) CHECK(rate(i) >= rate(i - 1) - 1e-9);
        CHECK(rate(last_anchor + 1) <= hi * 1.2);
    } else if (dout / din < lo - 1e-9) {
        CHECK(pts.back().output_seconds - pts[pts.size() - 2].output_seconds <= 1e-3 + 1e-12);
        CHECK(din - dout / lo <= 0.5 * bm.step_seconds + 1e-9);
    }
    CHECK(warp::mean_offset_to_beats({0.3, 0.85, 1.3}, beats) == Approx((0.0 + 0.05 + 0.0) / 3));
}

TEST_CASE("the beat map anchors the first footfalls though no rate from the start reaches their beats",
          "[beats]") {
    // A step every 0.55 s from 0.45 s, a beat every 0.6 s from 0.3 s: the first footfall's
    // beats need x0.67 or x2.0 from the start, beyond the range. The lead before the first
    // anchor is cut, and every footfall lands on a beat.
    std::vector<double> steps, beats;
    for (int k = 0; k < 10; ++k) steps.push_back(0.45 + 0.55 * k);
    for (int k = 0; k < 11; ++k) beats.push_back(0.3 + 0.6 * k);
    for (const double pinned : {0.0, 5.95}) {
        const warp::BeatMap bm = warp::plan_beat_map(steps, beats, 5.6, pinned, 1.0);
        REQUIRE(bm.placed);
        REQUIRE_FALSE(bm.anchors.empty());
        CHECK(bm.anchors.front().input_seconds == Approx(steps.front()));
        CHECK(bm.anchors.front().output_seconds == Approx(beats.front()));
        CHECK(bm.map.input_of_output(0.0) > 0.0);
        std::vector<double> mapped;
        for (double t : steps) mapped.push_back(bm.map.output_of_input(t));
        CHECK(warp::mean_offset_to_beats(mapped, beats) < 0.005);
        CHECK(bm.map.min_rate() >= 0.8 - 1e-9);
        CHECK(bm.map.max_rate() <= 1.25 * 0.6 / 0.55 + 1e-9);
    }
}

TEST_CASE("the beat map places a pace change up to 2x by the pairing needing least and says why", "[beats]") {
    std::vector<double> steps, beats;
    for (int k = 0; k < 10; ++k) steps.push_back(0.3 + 0.5 * k);
    for (int k = 0; k < 14; ++k) beats.push_back(0.3 + 0.36 * k);  // 1 per beat: x0.72; per 2: x1.44
    const warp::BeatMap bm = warp::plan_beat_map(steps, beats, 5.2, 0.0, 1.0);
    REQUIRE(bm.placed);
    CHECK(bm.steps == 1);
    CHECK(bm.beats == 1);
    CHECK(bm.pace == Approx(0.72));
    CHECK(bm.choice.find("1 step per beat") == 0);
    CHECK(bm.choice.find("1 step per 2 beats x1.44") != std::string::npos);
    // Between anchors the rate may go as far as 1.25x beyond the pairing's own pace (or 1).
    CHECK(bm.map.min_rate() >= 0.72 / 1.25 - 1e-9);
    CHECK(bm.map.min_rate() < 0.8);
    CHECK(bm.map.max_rate() <= 1.25 + 1e-9);
}

TEST_CASE("the beat map refuses a motion of one footfall with a reason the user can act on", "[beats]") {
    const warp::BeatMap bm = warp::plan_beat_map({0.5}, {0.3, 0.8, 1.3, 1.8}, 2.0, 2.0, 1.0);
    CHECK_FALSE(bm.placed);
    CHECK(bm.why.find("fewer than two footfalls") != std::string::npos);
    CHECK(bm.why.find("walk") != std::string::npos);
    CHECK(bm.map.output_seconds() == Approx(2.0));
}

TEST_CASE("sync --beats moves the walk's footfalls onto a sox click track and fits its duration",
          "[beats][sync_cli]") {
    TempDir dir;
    const std::string clicks = dir.file("clicks.wav"), out = dir.file("out.bvh"), rep = dir.file("r.json");
    // 120 BPM from 0.2 s, 6 s: the walk steps every ~0.527 s over 5.73 s.
    REQUIRE(run("sox -n -r 44100 -c 1 " + quote(clicks) +
                " synth 0.02 sine 2000 fade 0 0.02 0.018 pad 0.2 0.28 repeat 11") == 0);
    REQUIRE(run(quote(TFWARP_BINARY) + " sync " + quote(std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh") +
                " " + quote(out) + " --to " + quote(clicks) + " --beats --report " + quote(rep) +
                " >/dev/null") == 0);
    std::ifstream f(rep);
    const nlohmann::json j = nlohmann::json::parse(f);
    CHECK(j["placed"].get<bool>());
    CHECK(j["bpm"].get<double>() == Approx(120.0).margin(1.0));
    CHECK(j["output_frames"].get<std::size_t>() == 180);  // 6 s at 30 fps, exact
    const double before = j["mean_offset_ms"]["input_as_is"].get<double>();
    const double after = j["mean_offset_ms"]["output"].get<double>();
    CHECK(after < 0.5 * before);
    // Every anchored footfall is found in the output within 20 ms of its beat.
    const std::vector<double> outs = j["footfalls_out"].get<std::vector<double>>();
    for (const auto& a : j["anchors"]) {
        const double beat = a[1].get<double>();
        double nearest = 1e9;
        for (double t : outs) nearest = std::min(nearest, std::abs(t - beat));
        CHECK(nearest < 0.020);
    }
}

TEST_CASE("sync --beats by whole cycles puts the footfalls on a 100 BPM click track twice the walk's length",
          "[beats][sync_cli]") {
    TempDir dir;
    const std::string clicks = dir.file("clicks.wav");
    // 100 BPM from 0.1 s, 12 s: more than twice the 5.73 s walk, so cycles must be added.
    REQUIRE(run("sox -n -r 44100 -c 1 " + quote(clicks) +
                " synth 0.02 sine 2000 fade 0 0.02 0.018 pad 0.1 0.48 repeat 19") == 0);
    const nlohmann::json j = sync_beats_report(clicks, dir);
    CHECK(j["whole_cycles"].get<bool>());
    CHECK(j["placed"].get<bool>());
    CHECK(j["cycle_frames_added"].get<long long>() > 0);
    CHECK(j["output_frames"].get<std::size_t>() == 360);
    const double before = j["mean_offset_ms"]["input_as_is"].get<double>();
    const double fit = j["mean_offset_ms"]["duration_fit_only"].get<double>();
    const double after = j["mean_offset_ms"]["output"].get<double>();
    // Before this was the plain fit's offset (the cycle stretch spread its remainder over the
    // jumps): about 140 ms either way. Now the footfalls are found on the clicks.
    CHECK(after < 40.0);
    CHECK(after < 0.3 * before);
    CHECK(after < 0.3 * fit);
}

TEST_CASE("sync --beats lowers the footfall-to-beat offset on a drum track with pad, bass and noise",
          "[beats][sync_cli]") {
    TempDir dir;
    const std::string music = dir.file("drums.wav");
    av::write_audio_file(music, drum_track(12.0, 100.0, 0.15));
    const nlohmann::json j = sync_beats_report(music, dir);
    CHECK(j["bpm"].get<double>() == Approx(100.0).margin(1.5));
    CHECK(j["placed"].get<bool>());
    CHECK(j["output_frames"].get<std::size_t>() == 360);
    const double before = j["mean_offset_ms"]["input_as_is"].get<double>();
    const double after = j["mean_offset_ms"]["output"].get<double>();
    CHECK(after < 40.0);
    CHECK(after < 0.3 * before);
}

TEST_CASE("a drum pattern with the snare on 2 and 4 gives its beat, not half the tempo", "[beats]") {
    for (double bpm : {120.0, 126.0}) {
        const warp::Beats b = warp::track_beats(drum_track(12.0, bpm, 0.2));
        INFO("bpm " << bpm);
        CHECK(b.bpm == Approx(bpm).margin(1.5));
    }
}

TEST_CASE("after a tempo change the footfalls follow the new tempo onto its beats", "[beats]") {
    // 14 beats of 0.38 s, then 16 of 0.5 s: the median beat (0.5 s) would keep the first part's
    // rate (0.76 for steps of 0.5 s) out of reach of a range about the whole soundtrack's pace.
    std::vector<double> steps, beats;
    for (int k = 0; k < 30; ++k) steps.push_back(0.3 + 0.5 * k);
    for (int k = 0; k < 14; ++k) beats.push_back(0.3 + 0.38 * k);
    for (int k = 0; k < 16; ++k) beats.push_back(beats[13] + 0.5 * (k + 1));
    const double out_seconds = beats.back() + 0.45, in_seconds = 15.1;
    const warp::BeatMap bm = warp::plan_beat_map(steps, beats, in_seconds, out_seconds, 1.0);
    REQUIRE(bm.placed);
    CHECK(bm.steps == 1);
    CHECK(bm.anchors.size() >= 26);
    CHECK(bm.anchors.front().output_seconds < beats[3]);
    CHECK(bm.map.min_rate() >= 0.76 / warp::BeatMapParams{}.max_local - 1e-9);
}

TEST_CASE("a walk whose two steps differ beyond the pace range is placed with a warning", "[beats]") {
    std::vector<double> even, uneven, beats;
    for (int k = 0; k < 12; ++k) {
        even.push_back(0.4 + 0.55 * k);
        uneven.push_back(0.4 + 0.55 * k + (k % 2 ? 0.25 : 0.0));
    }
    for (int k = 0; k < 14; ++k) beats.push_back(0.3 + 0.5 * k);
    CHECK(warp::plan_beat_map(even, beats, 7.0, 7.0, 1.0).uneven.empty());
    const warp::BeatMap bm = warp::plan_beat_map(uneven, beats, 7.0, 7.0, 1.0);
    REQUIRE(bm.placed);
    REQUIRE(bm.steps == 1);
    CHECK(bm.uneven.find("uneven") != std::string::npos);
}
