// av::read_audio_any: libsndfile where it reads, FFmpeg for every other container, --stream,
// and the output extension check; and the tools' audio commands on an MP4.
#include <catch2/catch.hpp>

#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "media_fixtures.hpp"
#include "preview_fixtures.hpp"

using media_fixtures::quote;
using media_fixtures::run;
using media_fixtures::TempDir;

TEST_CASE("read_audio_any: WAV through libsndfile keeps its format; containers through FFmpeg",
          "[audio_input]") {
    TempDir dir;
    const av::AudioInput wav = av::read_audio_any(TFWARP_SOURCE_DIR "/media/voice.wav");
    CHECK(wav.decoder == "libsndfile");
    CHECK(wav.format.sndfile_format != 0);
    CHECK(wav.track.rate == 22050);

    struct Made {
        std::string name, args, codec;
    } made[] = {
        {"a.m4a", "-c:a aac", "aac"},        {"a.mkv", "-c:a libvorbis", "vorbis"},
        {"a.mp3", "-c:a libmp3lame", "mp3"}, {"a.opus", "-c:a libopus", "opus"},
        {"a.mov", "-c:a aac", "aac"},        {"a.webm", "-c:a libopus", "opus"},
    };
    for (const Made& m : made) {
        INFO(m.name);
        const std::string path = dir.file(m.name);
        REQUIRE(run("ffmpeg -v error -f lavfi -i sine=f=330:sample_rate=48000 -t 1.0 -ac 2 " + m.args + " " +
                    quote(path)) == 0);
        const av::AudioInput in = av::read_audio_any(path);
        // Debian 12's libsndfile 1.2 reads MP3 and Ogg/Opus itself; the rest goes to FFmpeg.
        CHECK((in.decoder == m.codec || in.decoder == "libsndfile"));
        CHECK((in.format.sndfile_format == 0) == (in.decoder != "libsndfile"));
        CHECK(in.track.channel_count() == 2);
        CHECK(in.track.seconds() == Approx(1.0).margin(0.03));
        const av::AudioInfo info = av::probe_audio_any(path);
        CHECK(info.frames == in.track.frames());
    }
}

TEST_CASE("read_audio_any: --stream picks a stream of a video and refuses a non-audio one", "[audio_input]") {
    TempDir dir;
    const std::string mp4 = dir.file("v.mp4");
    REQUIRE(
        run("ffmpeg -v error -f lavfi -i testsrc=size=64x48:rate=10 -f lavfi -i sine=f=440:sample_rate=44100 "
            "-f lavfi -i sine=f=880:sample_rate=22050 -map 0 -map 1 -map 2 -t 1 -c:v libx264 -pix_fmt "
            "yuv420p "
            "-c:a aac " +
            quote(mp4)) == 0);
    CHECK(av::read_audio_any(mp4).track.rate == 44100);
    CHECK(av::read_audio_any(mp4).stream == 1);
    CHECK(av::read_audio_any(mp4, 2).track.rate == 22050);
    CHECK_THROWS_WITH(av::read_audio_any(mp4, 0), Catch::Contains("stream 0 is video"));
    CHECK_THROWS_WITH(av::read_audio_any(mp4, 7), Catch::Contains("no stream 7"));

    std::string err;
    CHECK(preview_fixtures::tfwarp("info " + quote(mp4) + " --stream 2", &err) == 0);
    CHECK(preview_fixtures::tfwarp("cycle " + quote(mp4) + " --stream 2", &err) == 0);
    CHECK(preview_fixtures::tfwarp("info " + quote(mp4) + " --stream 0", &err) == 2);
    CHECK(err.find("stream 0 is video") != std::string::npos);
}

TEST_CASE("read_audio_any: a broken WAV keeps libsndfile's message; media extensions are refused as outputs",
          "[audio_input]") {
    TempDir dir;
    const std::string wav = dir.file("empty.wav");
    preview_fixtures::write_text(wav, "");
    CHECK_THROWS_AS(av::read_audio_any(wav), av::Error);
    CHECK_THROWS_WITH(av::check_audio_output_extension("out.mp4"),
                      Catch::Contains("write audio as .wav/.flac/.ogg/.aif"));
    CHECK_THROWS_WITH(av::check_audio_output_extension("out.m4a"), Catch::Contains("out.m4a"));
    CHECK_THROWS_WITH(av::check_audio_output_extension("out.xyz"), Catch::Contains("write audio as"));
    CHECK_NOTHROW(av::check_audio_output_extension("out.flac"));
    CHECK_NOTHROW(av::check_audio_output_extension("out.ogg"));
}
