// The preview plays in a browser: headless Chromium (Debian's `chromium`) loads the MP4 into a
// <video> element and the page writes what the element reports into the DOM.
// Checked on Debian 12's Chromium 156: H.264 + AAC decodes (canPlayType "probably",
// readyState 4, videoWidth set, a frame drawn to a canvas has the preview's colours); the
// mpeg4 fallback does not: canPlayType("mp4v.20.8") is "", the AAC track still loads
// (readyState 4, duration right) but videoWidth stays 0 — no picture.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "av/audio_file.hpp"
#include "media_fixtures.hpp"
#include "preview_fixtures.hpp"

using media_fixtures::capture;
using media_fixtures::quote;
using media_fixtures::TempDir;

namespace {

// "" when chromium is missing outside CI (the caller returns); fails in CI.
bool have_chromium() {
    if (media_fixtures::run("command -v chromium >/dev/null 2>&1") == 0) return true;
    const char* ci = std::getenv("CI");
    if (ci && *ci) FAIL("chromium is not installed (apt-get install --no-install-recommends chromium)");
    WARN("skipped: chromium is not installed");
    return false;
}

const char* kPage = R"(<!doctype html><html><body>
<video id="v" muted preload="auto"></video><canvas id="c" width="16" height="16"></canvas>
<pre id="out">pending</pre>
<script>
const v = document.getElementById('v'), out = document.getElementById('out');
const r = {h264: v.canPlayType('video/mp4; codecs="avc1.640028"'), mp4v: v.canPlayType('video/mp4; codecs="mp4v.20.8"'),
           aac: v.canPlayType('audio/mp4; codecs="mp4a.40.2"'), events: []};
function dump(tag) {
  r.events.push(tag); r.duration = v.duration; r.readyState = v.readyState;
  r.videoWidth = v.videoWidth; r.videoHeight = v.videoHeight; r.error = v.error ? v.error.code : 0;
  if (tag === 'loadeddata' && v.videoWidth > 0) try {
    const c = document.getElementById('c').getContext('2d');
    c.drawImage(v, 0, 0, 16, 16);
    const d = c.getImageData(8, 8, 1, 1).data;  // the centre of the skeleton panel
    r.centre = [d[0], d[1], d[2]];
  } catch (e) { r.canvas_error = String(e); }
  out.textContent = 'RESULT ' + JSON.stringify(r) + ' END';
}
['loadedmetadata', 'loadeddata', 'canplay', 'error'].forEach(e => v.addEventListener(e, () => dump(e)));
v.src = 'preview.mp4'; v.load(); dump('start');
</script></body></html>)";

nlohmann::json load_in_chromium(const TempDir& dir) {
    preview_fixtures::write_text(dir.file("page.html"), kPage);
    const std::string dom = capture(
        "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
        "--disable-component-update --disable-sync --no-first-run --allow-file-access-from-files "
        "--user-data-dir=" +
        quote(dir.file("profile")) +
        " --autoplay-policy=no-user-gesture-required --virtual-time-budget=5000 --dump-dom " +
        quote("file://" + dir.file("page.html")) + " 2>/dev/null");
    const auto a = dom.find("RESULT "), b = dom.find(" END", a);
    REQUIRE(a != std::string::npos);
    REQUIRE(b != std::string::npos);
    return nlohmann::json::parse(dom.substr(a + 7, b - a - 7));
}

}  // namespace

TEST_CASE("preview in Chromium: the H.264 MP4 loads with its duration and shows a picture",
          "[preview][browser]") {
    if (!have_chromium()) return;
    TempDir dir;
    const std::string bvh = dir.file("m.bvh"), wav = dir.file("a.wav");
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(60, 30, 20, 1.0));
    av::write_audio_file(wav, preview_fixtures::click_track(2.0, 0.5));
    REQUIRE(preview_fixtures::tfwarp("preview " + quote(dir.file("preview.mp4")) + " --motion " + quote(bvh) +
                                     " --audio " + quote(wav) + " --size 480x270 --quiet") == 0);
    const nlohmann::json r = load_in_chromium(dir);
    INFO(r.dump());
    CHECK(r["h264"] == "probably");
    CHECK(r["error"] == 0);
    CHECK(r["readyState"].get<int>() >= 2);  // HAVE_CURRENT_DATA: a frame is decoded
    CHECK(r["duration"].get<double>() == Approx(2.0).margin(0.03));
    CHECK(r["videoWidth"] == 480);
    CHECK(r["videoHeight"] == 270);
    REQUIRE(r.contains("centre"));
    // The panel background (about RGB 28, 31, 38), not black or white: a decoded picture.
    for (int c = 0; c < 3; ++c) {
        CHECK(r["centre"][c].get<int>() > 10);
        CHECK(r["centre"][c].get<int>() < 120);
    }
}

TEST_CASE("preview in Chromium: the mpeg4 fallback loads its audio but no picture", "[preview][browser]") {
    if (!have_chromium()) return;
    TempDir dir;
    const std::string bvh = dir.file("m.bvh"), wav = dir.file("a.wav");
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(60, 30, 20, 1.0));
    av::write_audio_file(wav, preview_fixtures::click_track(2.0, 0.5));
    REQUIRE(preview_fixtures::tfwarp("preview " + quote(dir.file("preview.mp4")) + " --motion " + quote(bvh) +
                                     " --audio " + quote(wav) + " --size 480x270 --codec mpeg4 --quiet") ==
            0);
    const nlohmann::json r = load_in_chromium(dir);
    INFO(r.dump());
    CHECK(r["mp4v"] == "");
    CHECK(r["duration"].get<double>() == Approx(2.0).margin(0.03));
    CHECK(r["videoWidth"] == 0);
}

TEST_CASE("films in Chromium: every MP4 the film commands write loads with its duration and picture",
          "[film][browser]") {
    if (!have_chromium()) return;
    TempDir dir;
    const std::string av_sync =
        "/usr/bin/python3 " + quote(std::string(TFWARP_SOURCE_DIR) + "/tests/film/av_sync.py");
    const std::string film = dir.file("film.mp4"), dub = dir.file("dub.wav");
    REQUIRE(media_fixtures::run(av_sync + " --make " + quote(film) + " --phase 0.3") == 0);
    REQUIRE(preview_fixtures::tfwarp("stretch " + quote(film) + " " + quote(dub) + " --factor 1.2") == 0);
    const std::vector<std::pair<std::string, double>> commands = {
        {"stretch " + quote(film) + " OUT --factor 1.5 --preset ultrafast", 9.0},
        {"sync " + quote(dub) + " OUT --to " + quote(film) + " --keep-original", 6.3},
        {"align " + quote(film) + " " + quote(dub) + " OUT", 6.3},
        {"sync " + quote(film) + " OUT --to " + quote(dub) + " --preset ultrafast", 7.56},
    };
    for (const auto& [command, seconds] : commands) {
        TempDir page;
        std::string cmd = command;
        cmd.replace(cmd.find("OUT"), 3, quote(page.file("preview.mp4")));
        REQUIRE(preview_fixtures::tfwarp(cmd) == 0);
        const nlohmann::json r = load_in_chromium(page);
        INFO(command << " -> " << r.dump());
        CHECK(r["error"] == 0);
        CHECK(r["readyState"].get<int>() >= 2);
        CHECK(r["duration"].get<double>() == Approx(seconds).margin(0.05));
        CHECK(r["videoWidth"] == 320);
    }
}
