// Banded DTW alignment: recovers a known warp of a feature sequence, respects the rate limit
// and protected regions, and tells an unrelated pair apart.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "warp/dtw.hpp"
#include "warp/features.hpp"

namespace {

// A smooth random "spectrogram": each dimension a sum of slow sinusoids.
struct Source {
    std::vector<double> freq, phase;
    std::size_t dims = 8;
    explicit Source(unsigned seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> f(0.5, 4.0), p(0.0, 6.28);
        for (std::size_t k = 0; k < dims * 3; ++k) {
            freq.push_back(f(rng));
            phase.push_back(p(rng));
        }
    }
    float at(std::size_t d, double t) const {
        double v = 0;
        for (int k = 0; k < 3; ++k) v += std::sin(freq[d * 3 + k] * t * 6.28 / 2.0 + phase[d * 3 + k]);
        return static_cast<float>(v);
    }
};

warp::FeatureFrames frames_of(const Source& s, double seconds, double hop, double (*warp_fn)(double)) {
    warp::FeatureFrames f;
    const auto n = static_cast<std::size_t>(std::lround(seconds / hop)) + 1;
    f.hop_seconds = seconds / static_cast<double>(n - 1);
    f.dims = s.dims;
    for (std::size_t k = 0; k < n; ++k) {
        const double t = warp_fn(static_cast<double>(k) * f.hop_seconds);
        for (std::size_t d = 0; d < s.dims; ++d) f.values.push_back(s.at(d, t));
        f.energy_db.push_back(0.0f);
    }
    return f;
}

double identity(double t) { return t; }
// Dub time -> guide time of the test's dub: rate 1 +- 0.2, a slow wobble.
double dub_to_guide(double t) { return t + 0.2 * std::sin(t * 0.9) / 0.9 * 0.9; }

}  // namespace

TEST_CASE("DTW recovers a known smooth warp within a frame", "[dtw]") {
    const Source src(1);
    const double dub_seconds = 8.0;
    const warp::FeatureFrames guide = frames_of(src, dub_to_guide(dub_seconds), 0.01, identity);
    const warp::FeatureFrames dub = frames_of(src, dub_seconds, 0.01, dub_to_guide);
    const warp::Alignment al = warp::align_features(guide, dub, dub_to_guide(dub_seconds), dub_seconds);
    double worst = 0;
    for (double t = 0; t <= dub_seconds; t += 0.05)
        worst = std::max(worst, std::abs(al.map.output_of_input(t) - dub_to_guide(t)));
    CHECK(worst < 0.012);
    CHECK(al.confidence > 0.8);
    CHECK(al.map.input_seconds() == Approx(dub_seconds));
    CHECK(al.map.output_seconds() == Approx(dub_to_guide(dub_seconds)));
}

TEST_CASE("DTW map keeps every local rate within the rate limit", "[dtw]") {
    const Source src(2);
    const warp::FeatureFrames guide = frames_of(src, 6.0, 0.01, identity);
    // The dub runs 3x too fast for one second: the limit 1.5 must clip it, not follow it.
    auto fast = [](double t) { return t < 2 ? t : t < 3 ? 2 + 3 * (t - 2) : std::min(6.0, 5 + (t - 3)); };
    static double (*fn)(double) = nullptr;
    static decltype(fast) keep = fast;
    fn = [](double t) { return keep(t); };
    const warp::FeatureFrames dub = frames_of(src, 4.0, 0.01, fn);
    warp::DtwParams p;
    p.max_rate = 1.5;
    p.max_shift_seconds = 1.5;
    const warp::Alignment al = warp::align_features(guide, dub, 6.0, 4.0, p);
    CHECK(al.map.max_rate() <= 1.5 * 1.01);
    CHECK(al.map.min_rate() >= 1 / 1.5 / 1.01);
}

TEST_CASE("DTW keeps a protected region at rate 1", "[dtw]") {
    const Source src(3);
    const double dub_seconds = 8.0;
    const warp::FeatureFrames guide = frames_of(src, dub_to_guide(dub_seconds), 0.01, identity);
    const warp::FeatureFrames dub = frames_of(src, dub_seconds, 0.01, dub_to_guide);
    warp::DtwParams p;
    p.protect = {{2.0, 3.0}};
    const warp::Alignment al = warp::align_features(guide, dub, dub_to_guide(dub_seconds), dub_seconds, p);
    const double a = al.map.output_of_input(2.02), b = al.map.output_of_input(2.98);
    CHECK((b - a) / 0.96 == Approx(1.0).margin(0.003));
    // Outside it the warp is still followed.
    CHECK(std::abs(al.map.output_of_input(6.0) - dub_to_guide(6.0)) < 0.02);
}

TEST_CASE("DTW gives an unrelated dub low confidence", "[dtw]") {
    const Source a(4), b(5);
    const warp::FeatureFrames guide = frames_of(a, 6.0, 0.01, identity);
    const warp::FeatureFrames dub = frames_of(b, 6.0, 0.01, identity);
    const warp::Alignment same = warp::align_features(guide, frames_of(a, 6.0, 0.01, identity), 6.0, 6.0);
    const warp::Alignment other = warp::align_features(guide, dub, 6.0, 6.0);
    CHECK(same.confidence > 0.9);
    CHECK(other.confidence < 0.45);
    REQUIRE(!other.segments.empty());
}

TEST_CASE("DTW refuses durations the rate limit cannot join and bad protected regions", "[dtw]") {
    const Source src(6);
    const warp::FeatureFrames g = frames_of(src, 6.0, 0.01, identity);
    const warp::FeatureFrames d = frames_of(src, 2.0, 0.01, identity);
    CHECK_THROWS_WITH(warp::align_features(g, d, 6.0, 2.0), Catch::Contains("rate limit"));
    warp::DtwParams p;
    p.protect = {{1.0, 9.0}};
    CHECK_THROWS_WITH(warp::align_features(g, g, 6.0, 6.0, p), Catch::Contains("inside the dub"));
    CHECK_THROWS_WITH(warp::align_features(g, warp::FeatureFrames{}, 6.0, 0.0), Catch::Contains("empty"));
}

TEST_CASE("Features of one signal at two rates agree frame for frame", "[dtw][features]") {
    auto tone = [](double rate) {
        warp::Track t = warp::make_track(1, static_cast<std::size_t>(2.0 * rate), rate);
        for (std::size_t i = 0; i < t.frames(); ++i) {
            const double s = static_cast<double>(i) / rate;
            const double f = s < 1 ? 440 : 1200;  // a change half way
            t.channels[0][i] = static_cast<float>(0.3 * std::sin(6.283185 * f * s));
        }
        return t;
    };
    const warp::FeatureFrames a = warp::compute_features(tone(16000));
    const warp::FeatureFrames b = warp::compute_features(tone(44100));
    REQUIRE(a.frames() == b.frames());
    REQUIRE(a.dims == b.dims);
    // Every frame of one is nearest to the same frame of the other (what alignment needs).
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < a.frames(); ++i) {
        double best = 1e30;
        std::size_t best_k = 0;
        for (std::size_t k = 0; k < b.frames(); ++k) {
            double d = 0;
            for (std::size_t j = 0; j < a.dims; ++j) d += std::pow(a.frame(i)[j] - b.frame(k)[j], 2);
            if (d < best) best = d, best_k = k;
        }
        // Steady tone: any frame of the same half is as good.
        if ((best_k < b.frames() / 2) != (i < a.frames() / 2)) ++wrong;
    }
    CHECK(wrong <= 2);
    CHECK(a.hop_seconds == Approx(0.01).epsilon(0.01));
}

TEST_CASE("Feature slopes are the levels' regression over five frames, scaled by the weight", "[features]") {
    warp::Track t = warp::make_track(1, 16000, 16000.0);
    for (std::size_t i = 0; i < t.frames(); ++i) {
        const double s = static_cast<double>(i) / 16000.0;
        t.channels[0][i] = static_cast<float>((0.05 + 0.3 * s) * std::sin(6.283185 * (300 + 900 * s) * s));
    }
    warp::FeatureParams plain, sloped;
    plain.delta_weight = 0.0;
    sloped.delta_weight = 2.0;
    const warp::FeatureFrames a = warp::compute_features(t, plain);
    const warp::FeatureFrames b = warp::compute_features(t, sloped);
    REQUIRE(b.dims == 2 * a.dims);
    REQUIRE(b.frames() == a.frames());
    const auto last = static_cast<long>(a.frames()) - 1;
    auto level = [&](long k, std::size_t d) {
        return a.frame(static_cast<std::size_t>(std::clamp(k, 0L, last)))[d];
    };
    double worst = 0, largest = 0;
    for (long k = 0; k <= last; ++k)
        for (std::size_t d = 0; d < a.dims; ++d) {
            double num = 0;
            for (long n = 1; n <= 2; ++n) num += static_cast<double>(n) * (level(k + n, d) - level(k - n, d));
            const double want = 2.0 * num / 10.0;
            const float* row = b.frame(static_cast<std::size_t>(k));
            CHECK(row[d] == level(k, d));
            worst = std::max(worst, std::abs(row[a.dims + d] - want));
            largest = std::max(largest, std::abs(want));
        }
    CHECK(largest > 0.05);
    CHECK(worst < 1e-5);
}

TEST_CASE("Features computed block by block are exactly the whole track's, for any block sizes",
          "[dtw][features]") {
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.05f);
    for (const std::size_t channels : {std::size_t{1}, std::size_t{2}}) {
        // Lengths: shorter than one analysis window, a few frames, and a second and a half.
        for (const std::size_t n : {std::size_t{100}, std::size_t{3001}, std::size_t{24000}}) {
            warp::Track t = warp::make_track(channels, n, 16000.0);
            for (std::size_t c = 0; c < channels; ++c)
                for (std::size_t i = 0; i < n; ++i)
                    t.channels[c][i] =
                        static_cast<float>(0.3 * std::sin(0.05 * static_cast<double>(i * (c + 1)))) +
                        noise(rng);
            for (const warp::FeatureKind kind : {warp::FeatureKind::LogMel, warp::FeatureKind::Mfcc}) {
                INFO("channels " << channels << ", frames " << n << ", kind " << static_cast<int>(kind));
                warp::FeatureParams params;
                params.kind = kind;
                const warp::FeatureFrames whole = warp::compute_features(t, params);
                warp::FeatureStream stream(channels, n, t.rate, params);
                std::uniform_int_distribution<std::size_t> size(1, 700);
                for (std::size_t at = 0; at < n;) {
                    const std::size_t k = std::min(n - at, size(rng));
                    std::vector<const float*> planar;
                    for (const auto& ch : t.channels) planar.push_back(ch.data() + at);
                    stream.push(planar.data(), k);
                    at += k;
                }
                const warp::FeatureFrames blocks = stream.finish();
                REQUIRE(blocks.frames() == whole.frames());
                REQUIRE(blocks.dims == whole.dims);
                REQUIRE(blocks.hop_seconds == whole.hop_seconds);
                REQUIRE(blocks.values == whole.values);
                REQUIRE(blocks.energy_db == whole.energy_db);
            }
        }
    }
}

namespace {

// Frames of `src` from t0 for `seconds` (loud), or `seconds` of a flat, quiet pause.
void append_speech(warp::FeatureFrames& f, const Source& src, double t0, double seconds) {
    const auto n = static_cast<std::size_t>(std::lround(seconds / 0.01));
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t d = 0; d < src.dims; ++d)
            f.values.push_back(src.at(d, t0 + 0.01 * static_cast<double>(k)));
        f.energy_db.push_back(0.0f);
    }
}
void append_pause(warp::FeatureFrames& f, std::size_t dims, double seconds) {
    const auto n = static_cast<std::size_t>(std::lround(seconds / 0.01));
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t d = 0; d < dims; ++d) f.values.push_back(-1.0f);
        f.energy_db.push_back(-90.0f);
    }
}
// Two words of `src` with a pause of `pause` seconds between them.
warp::FeatureFrames two_words(const Source& src, double pause) {
    warp::FeatureFrames f;
    f.dims = src.dims;
    f.hop_seconds = 0.01;
    append_speech(f, src, 0.0, 1.0);
    append_pause(f, src.dims, pause);
    append_speech(f, src, 1.0, 1.0);
    return f;
}
double seconds_of(const warp::FeatureFrames& f) { return 0.01 * static_cast<double>(f.frames() - 1); }

}  // namespace

TEST_CASE("DTW crosses a pause six times longer in the guide and keeps the next onset", "[dtw]") {
    const Source src(6);
    const warp::FeatureFrames guide = two_words(src, 0.6), dub = two_words(src, 0.1);
    const warp::Alignment al = warp::align_features(guide, dub, seconds_of(guide), seconds_of(dub));
    // The second word starts at 1.1 s in the dub and at 1.6 s in the guide: at rate 2 the
    // 0.1 s pause could only reach 1.3 s.
    CHECK(std::abs(al.map.output_of_input(1.1) - 1.6) < 0.015);
    CHECK(std::abs(al.map.output_of_input(0.5) - 0.5) < 0.015);
    // In speech the rate limit still holds: the words themselves are not stretched.
    const double word = al.map.output_of_input(1.9) - al.map.output_of_input(1.2);
    CHECK(word / 0.7 == Approx(1.0).margin(0.05));
}

TEST_CASE("DTW ends a steep pause crossing at the next word's rate", "[dtw]") {
    const Source src(6);
    const warp::FeatureFrames guide = two_words(src, 0.6), dub = two_words(src, 0.1);
    const warp::Alignment al = warp::align_features(guide, dub, seconds_of(guide), seconds_of(dub));
    // The pause itself is crossed at about 6; its last 40 ms before the word (1.1 s in the dub)
    // within the rate limit, so a dub onset a frame early lands a frame early, not six.
    const double middle = (al.map.output_of_input(1.05) - al.map.output_of_input(1.01)) / 0.04;
    const double end = (al.map.output_of_input(1.1) - al.map.output_of_input(1.06)) / 0.04;
    CHECK(middle > 4.0);
    CHECK(end <= 2.0 + 1e-6);
    CHECK(std::abs(al.map.output_of_input(1.1) - 1.6) < 0.015);
}

TEST_CASE("DTW squeezes a long dub pause without touching the words", "[dtw]") {
    const Source src(7);
    const warp::FeatureFrames guide = two_words(src, 0.1), dub = two_words(src, 0.6);
    const warp::Alignment al = warp::align_features(guide, dub, seconds_of(guide), seconds_of(dub));
    CHECK(std::abs(al.map.output_of_input(1.6) - 1.1) < 0.015);
    CHECK(std::abs(al.map.output_of_input(0.9) - 0.9) < 0.015);
}

TEST_CASE("DTW keeps the onset after a guide pause the dub barely has", "[dtw]") {
    // 40 ms in the dub is too short to be a pause of its own: the path crosses the guide's
    // 0.3 s by holding dub frames, and the smoothing must not spread that into the words.
    const Source src(8);
    const warp::FeatureFrames guide = two_words(src, 0.3), dub = two_words(src, 0.04);
    const warp::Alignment al = warp::align_features(guide, dub, seconds_of(guide), seconds_of(dub));
    // Averaged across the kink (rate about 7 into rate 1) the onset would move by ~100 ms; the
    // path itself may land a few frames off (each pause step has a cost).
    CHECK(std::abs(al.map.output_of_input(1.04) - 1.3) < 0.03);
    CHECK(std::abs(al.map.output_of_input(1.1) - 1.36) < 0.015);
    CHECK(std::abs(al.map.output_of_input(0.95) - 0.95) < 0.015);
    // The held frames' steep run enters the word at the word's rate, as a chord does.
    INFO("map at 1.00 .. 1.06 s: " << al.map.output_of_input(1.0) << " " << al.map.output_of_input(1.02)
                                   << " " << al.map.output_of_input(1.03) << " "
                                   << al.map.output_of_input(1.04) << " " << al.map.output_of_input(1.06));
    CHECK((al.map.output_of_input(1.04) - al.map.output_of_input(1.02)) / 0.02 <= 2.0 + 1e-6);
}

TEST_CASE("DTW segments report how steeply the map enters a word after a pause", "[dtw]") {
    const Source src(9);
    const warp::FeatureFrames dub = two_words(src, 0.1);
    const warp::FeatureFrames long_pause = two_words(src, 0.6), same_pause = two_words(src, 0.1);
    const warp::Alignment steep =
        warp::align_features(long_pause, dub, seconds_of(long_pause), seconds_of(dub));
    const warp::Alignment flat =
        warp::align_features(same_pause, dub, seconds_of(same_pause), seconds_of(dub));
    REQUIRE(steep.segments.size() == 3);
    REQUIRE(flat.segments.size() == 3);
    // No word starts in the first second; the second word starts at 1.1 s in the dub, where
    // the map has just crossed 0.6 s of guide in 0.1 s of dub (or 0.1 s in 0.1 s).
    CHECK(steep.segments[0].entry_rate == 0.0);
    CHECK(steep.segments[1].entry_rate > 3.0);
    CHECK(flat.segments[1].entry_rate == Approx(1.0).margin(0.2));
}

namespace {

// 0.5 s of a loud tone, 0.5 s of the same tone `tail_db` under it, 0.5 s of `noise` (white,
// its amplitude) or digital silence.
warp::Track tone_tail_pause(double tail_db, float noise) {
    const double rate = 16000.0;
    const std::size_t part = 8000;
    warp::Track t = warp::make_track(1, 3 * part, rate);
    std::mt19937 rng(3);
    std::normal_distribution<float> white(0.0f, 1.0f);
    const double tail = std::pow(10.0, -tail_db / 20.0);
    for (std::size_t i = 0; i < 3 * part; ++i) {
        const double s = std::sin(2.0 * M_PI * 440.0 * static_cast<double>(i) / rate);
        const double gain = i < part ? 0.5 : i < 2 * part ? 0.5 * tail : 0.0;
        t.channels[0][i] = static_cast<float>(gain * s) + (noise > 0 ? noise * white(rng) : 0.0f);
    }
    return t;
}

std::unique_ptr<warp::FeatureStream> pushed(const warp::Track& t, const warp::FeatureParams& params = {}) {
    auto s = std::make_unique<warp::FeatureStream>(t.channel_count(), t.frames(), t.rate, params);
    const float* planar[] = {t.channels[0].data()};
    s->push(planar, t.frames());
    return s;
}

// The loudest band's level (the tone's), averaged over frames [a, b).
double mean_level(const warp::FeatureFrames& f, std::size_t a, std::size_t b) {
    const float* loud = f.frame(20);
    const auto d = static_cast<std::size_t>(std::max_element(loud, loud + f.dims) - loud);
    double sum = 0.0;
    for (std::size_t k = a; k < b; ++k) sum += f.frame(k)[d];
    return sum / static_cast<double>(b - a);
}

}  // namespace

TEST_CASE("A take's quiet depth is shallower the louder its noise; silence gives the deepest floor",
          "[features]") {
    const warp::Track clean = tone_tail_pause(50.0, 0.0f);
    CHECK(pushed(clean)->quiet_depth_db() == warp::kFeatureFloorDb);
    const double faint = pushed(tone_tail_pause(50.0, 1e-3f))->quiet_depth_db();
    const double loud = pushed(tone_tail_pause(50.0, 1e-2f))->quiet_depth_db();
    CHECK(faint < warp::kFeatureFloorDb);
    CHECK(loud < faint - 15.0);  // ten times the noise amplitude: about 20 dB shallower
    CHECK(loud > 0.0);
    CHECK(warp::shared_floor_db(80.0, 35.0) == 35.0);
    CHECK(warp::shared_floor_db(42.0, 80.0) == 42.0);
    CHECK(warp::shared_floor_db(5.0, 80.0) == warp::kMinSharedFloorDb);
}

TEST_CASE("Levels under the shared floor are one level: a faint tail reads as the pause after it",
          "[features]") {
    warp::FeatureParams params;
    params.normalise = false;
    params.delta_weight = 0.0;
    const warp::Track t = tone_tail_pause(50.0, 0.0f);
    const warp::FeatureFrames deep = pushed(t, params)->finish();
    REQUIRE(deep.values == pushed(t, params)->finish(warp::kFeatureFloorDb).values);
    const warp::FeatureFrames shallow = pushed(t, params)->finish(30.0);
    // Frames well inside each part (the 25 ms windows clear of the joins).
    auto contrast = [](const warp::FeatureFrames& f) {
        const double loud = mean_level(f, 10, 40), tail = mean_level(f, 60, 90),
                     pause = mean_level(f, 110, 140);
        return (tail - pause) / (loud - pause);
    };
    CHECK(contrast(deep) > 0.3);  // 50 dB under the tone, 30 above the deepest floor
    CHECK(std::abs(contrast(shallow)) < 0.05);
}
