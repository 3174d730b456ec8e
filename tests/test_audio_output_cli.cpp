// What an audio output file holds: a lossy or coded input written as PCM (float stays float) in
// every output container, and a WAV written into a pipe with a header a stream reader can trust.
// Run through the real binary.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <sndfile.h>

#include "cli_helpers.hpp"
#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::contains;
using tfwarp_test::make_wav;
using tfwarp_test::quote;
using tfwarp_test::Run;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;
using tfwarp_test::tfwarp;

namespace {

std::uint32_t u32_at(const std::string& bytes, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
}

// Offset of the chunk `id` in a RIFF file's bytes (npos when absent).
std::size_t chunk_at(const std::string& bytes, const std::string& id) {
    std::size_t at = 12;
    while (at + 8 <= bytes.size()) {
        if (bytes.compare(at, 4, id) == 0) return at;
        const std::uint32_t size = u32_at(bytes, at + 4);
        if (size == 0xFFFFFFFFu) break;
        at += 8 + size + (size & 1);
    }
    return std::string::npos;
}

}  // namespace

TEST_CASE("lossy and coded inputs are written as PCM, float stays float, in every output container",
          "[cli]") {
    TempDir dir;
    const int rate = 16000;
    const std::size_t n = 16000;
    std::vector<float> tone(n);
    for (std::size_t i = 0; i < n; ++i)
        tone[i] = static_cast<float>(0.4 * std::sin(2 * M_PI * 330.0 * i / rate));
    struct Source {
        std::string name;
        int format;
        int wav_type;  // the sample type a WAV or AIFF output must get
    };
    const std::vector<Source> sources = {
        {"pcm16.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, SF_FORMAT_PCM_16},
        {"pcm24.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_24, SF_FORMAT_PCM_24},
        {"float.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, SF_FORMAT_FLOAT},
        {"adpcm.wav", SF_FORMAT_WAV | SF_FORMAT_IMA_ADPCM, SF_FORMAT_PCM_16},
        {"ulaw.wav", SF_FORMAT_WAV | SF_FORMAT_ULAW, SF_FORMAT_PCM_16},
        {"gsm.wav", SF_FORMAT_WAV | SF_FORMAT_GSM610, SF_FORMAT_PCM_16},
        {"pcm16.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, SF_FORMAT_PCM_16},
        {"vorbis.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, SF_FORMAT_PCM_16},
        {"opus.ogg", SF_FORMAT_OGG | SF_FORMAT_OPUS, SF_FORMAT_PCM_16},
        {"mp3.mp3", SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, SF_FORMAT_PCM_16},
        {"pcm16.aif", SF_FORMAT_AIFF | SF_FORMAT_PCM_16, SF_FORMAT_PCM_16},
    };
    for (const Source& s : sources) {
        SF_INFO probe{};
        probe.format = s.format;
        probe.channels = 1;
        probe.samplerate = s.format == (SF_FORMAT_OGG | SF_FORMAT_OPUS) ? 48000 : rate;
        REQUIRE(sf_format_check(&probe));  // every codec here is one Debian's libsndfile writes
        const std::string in = dir.file(s.name);
        std::vector<float> src = tone;
        if (probe.samplerate != rate) src.resize(3 * n, 0.1f);
        tfwarp_test::write_raw_float(in, s.format, probe.samplerate, 1, src);
        for (const std::string ext : {"wav", "aif", "flac", "ogg"}) {
            const std::string out = dir.file("out." + ext);
            const Run r = tfwarp({"stretch", in, out, "--factor", "1.25"});
            INFO(s.name << " -> ." << ext << ": " << r.err);
            REQUIRE(r.status == 0);
            const int type = tfwarp_test::read_raw(out).format & SF_FORMAT_SUBMASK;
            if (ext == "wav" || ext == "aif") CHECK(type == s.wav_type);
            if (ext == "flac") CHECK((type == SF_FORMAT_PCM_16 || type == SF_FORMAT_PCM_24));
            if (ext == "ogg") CHECK((type == SF_FORMAT_VORBIS || type == SF_FORMAT_OPUS));
            CHECK(contains(r.out, ext == "aif"    ? "AIFF"
                                  : ext == "ogg"  ? "OGG"
                                  : ext == "flac" ? "FLAC"
                                                  : "WAV"));
        }
    }
}

TEST_CASE("a WAV written into a pipe has a header a stream reader can trust", "[cli]") {
    TempDir dir;
    const std::size_t n = 30000;
    const std::string in = make_wav(dir, "in.wav", n);
    const std::string file_out = dir.file("file.wav"), known = dir.file("known.wav"),
                      piped = dir.file("piped.wav"), unknown = dir.file("unknown.wav"),
                      streamed = dir.file("streamed.wav");
    REQUIRE(tfwarp({"stretch", in, file_out, "--factor", "1.2"}).status == 0);
    // The input as a streaming writer leaves it: both sizes say "to the end".
    std::string stream_bytes = slurp(in);
    const std::size_t in_data = chunk_at(stream_bytes, "data");
    REQUIRE(in_data != std::string::npos);
    for (const std::size_t at : {std::size_t{4}, in_data + 4}) stream_bytes.replace(at, 4, 4, '\xff');
    std::ofstream(streamed, std::ios::binary) << stream_bytes;
    const std::string bin = quote(TFWARP_BINARY);
    const auto through_pipe = [&](const std::string& source, const std::string& out) {
        return std::system(
            ("/bin/sh -c " +
             quote(source + " | " + bin + " stretch - - --factor 1.2 2>/dev/null" + " | cat > " + quote(out)))
                .c_str());
    };
    // A file of known length, or a pipe whose header states it: the exact sizes.
    REQUIRE(std::system(("/bin/sh -c " + quote(bin + " stretch " + quote(in) +
                                               " - --factor 1.2 2>/dev/null | cat > " + quote(known)))
                            .c_str()) == 0);
    REQUIRE(through_pipe("cat " + quote(in), piped) == 0);
    // A stream of unknown length: the sizes say "to the end".
    REQUIRE(through_pipe("cat " + quote(streamed), unknown) == 0);
    const std::string expected = slurp(file_out), u = slurp(unknown);
    for (const std::string& path : {known, piped}) {
        const std::string k = slurp(path);
        INFO(path);
        REQUIRE(k.size() > 44);
        REQUIRE(k.compare(0, 4, "RIFF") == 0);
        CHECK(u32_at(k, 4) + 8 == k.size());
        const std::size_t data = chunk_at(k, "data");
        REQUIRE(data != std::string::npos);
        CHECK(u32_at(k, data + 4) == std::llround(1.2 * n) * 2);
        CHECK(data + 8 + u32_at(k, data + 4) == k.size());
        CHECK(tfwarp_test::read_raw(path).samples == tfwarp_test::read_raw(file_out).samples);
    }

    REQUIRE(u.compare(0, 4, "RIFF") == 0);
    const std::size_t udata = chunk_at(u, "data");
    REQUIRE(udata != std::string::npos);
    CHECK(u32_at(u, udata + 4) == 0xFFFFFFFFu);
    CHECK(u.substr(udata + 8) == expected.substr(chunk_at(expected, "data") + 8));
}
