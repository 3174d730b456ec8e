// BVH reader and writer: every real file in ../shared/media/motion loads with what its MANIFEST
// says, a written file reads back identical, and malformed text gives av::Error naming the
// right line (or a warning where the file is still usable) and never anything worse.
#include "av/bvh.hpp"
#include "av/error.hpp"
#include "media_fixtures.hpp"
#include "shared_data.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace {

// What the parser says about `text`: "" when it parses, the av::Error message otherwise.
// Any other exception escapes and fails the test.
std::string error_of(const std::string& text, std::vector<std::string>* warnings = nullptr) {
    try {
        av::parse_bvh(text, "walk.bvh", warnings);
    } catch (const av::Error& e) {
        return e.what();
    }
    return "";
}

// A small valid file; the numbers on the left are its line numbers, which the malformed
// cases below rely on.
const char* const kSmall =
    "HIERARCHY\n"                                                                 // 1
    "ROOT Hips\n"                                                                 // 2
    "{\n"                                                                         // 3
    "\tOFFSET 0 0 0\n"                                                            // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "\tJOINT Leg\n"                                                               // 6
    "\t{\n"                                                                       // 7
    "\t\tOFFSET 0 -1 0\n"                                                         // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "\t\tEnd Site\n"                                                              // 10
    "\t\t{\n"                                                                     // 11
    "\t\t\tOFFSET 0 -1 0\n"                                                       // 12
    "\t\t}\n"                                                                     // 13
    "\t}\n"                                                                       // 14
    "}\n"                                                                         // 15
    "MOTION\n"                                                                    // 16
    "Frames: 2\n"                                                                 // 17
    "Frame Time: 0.04\n"                                                          // 18
    "1 2 3 10 20 30 1.5 2.5 3.5\n"                                                // 19
    "4 5 6 40 50 60 4.5 5.5 6.5\n";                                               // 20

std::vector<std::string> lines_of(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

// kSmall with line `n` (1-based) replaced by `text`, or removed when `remove`.
std::string small_with_line(std::size_t n, const std::string& text, bool remove = false) {
    std::string out;
    const auto lines = lines_of(kSmall);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (i + 1 == n) {
            if (!remove) out += text + "\n";
        } else {
            out += lines[i] + "\n";
        }
    }
    return out;
}

// kSmall cut after line `n`, plus `tail`.
std::string small_up_to_line(std::size_t n, const std::string& tail = "") {
    std::string out;
    const auto lines = lines_of(kSmall);
    for (std::size_t i = 0; i < n && i < lines.size(); ++i) out += lines[i] + "\n";
    return out + tail;
}

void require_same(const av::Bvh& a, const av::Bvh& b) {
    REQUIRE(a.joints.size() == b.joints.size());
    for (std::size_t i = 0; i < a.joints.size(); ++i) {
        const av::BvhJoint& x = a.joints[i];
        const av::BvhJoint& y = b.joints[i];
        CHECK(x.name == y.name);
        CHECK(x.parent == y.parent);
        CHECK(x.offset == y.offset);
        CHECK(x.channels == y.channels);
        CHECK(x.has_end_site == y.has_end_site);
        CHECK(x.end_offset == y.end_offset);
        CHECK(x.end_site_name == y.end_site_name);
    }
    CHECK(a.frame_time == b.frame_time);
    CHECK(a.channel_count == b.channel_count);
    REQUIRE(a.values.size() == b.values.size());
    CHECK(a.values == b.values);  // exact: the writer prints shortest round-trip values
}

struct RealFile {
    const char* name;
    std::size_t joints, frames, channels;
    const char* order;  // every rotating joint's order in this file
    double frame_time;  // as read: the printed Frame Time snapped to the rate it rounds from
};

const RealFile kRealFiles[] = {
    {"bandai1_kick_normal_001.bvh", 22, 358, 132, "ZXY", 1.0 / 30},
    {"bandai1_walk_active_001.bvh", 22, 146, 132, "ZXY", 1.0 / 30},
    {"bandai1_walk_normal_001.bvh", 22, 195, 132, "ZXY", 1.0 / 30},
    {"bandai2_walk_normal_001.bvh", 22, 273, 132, "ZXY", 1.0 / 30},
    {"bvhpython_test_freebvh.bvh", 55, 69, 168, "ZYX", 1.0 / 30},
    {"fairmotion_cmu_01_01.bvh", 31, 2752, 96, "ZYX", 1.0 / 120},
    {"fairmotion_sinusoidal.bvh", 4, 120, 15, "XYZ", 1.0 / 60},
    {"games105_walk_forward.bvh", 20, 100, 63, "XYZ", 0.01},
};

}  // namespace

TEST_CASE("every real BVH file loads with the joints, frames, orders and frame time of its MANIFEST",
          "[bvh]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const RealFile& f : kRealFiles) {
        INFO(f.name);
        std::vector<std::string> warnings;
        const av::Bvh b = av::read_bvh(dir + "/" + f.name, &warnings);
        CHECK(warnings.empty());  // all of these have Frames: equal to their rows
        CHECK(b.joints.size() == f.joints);
        CHECK(b.frames() == f.frames);
        CHECK(b.channel_count == f.channels);
        CHECK(b.values.size() == f.frames * f.channels);
        CHECK(b.frame_time == f.frame_time);
        CHECK(b.joints[0].parent == -1);
        for (std::size_t j = 0; j < b.joints.size(); ++j) {
            CHECK(b.rotation_order(j) == f.order);
            if (j > 0) CHECK(b.joints[j].parent < static_cast<int>(j));
        }
        // the root carries travel
        const auto pos = b.position_channels(0);
        CHECK(pos[0] == 0);
        CHECK(pos[1] == 1);
        CHECK(pos[2] == 2);
    }
}

TEST_CASE("real BVH files: the quirks named in the MANIFEST are read correctly", "[bvh]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;

    SECTION("CMU: Frame Time .0083333, ZYX, first and last values") {
        const av::Bvh b = av::read_bvh(dir + "/fairmotion_cmu_01_01.bvh");
        CHECK(b.frame_time == 1.0 / 120);
        CHECK(b.joints[0].name == "Hips");
        CHECK(b.joints[1].name == "LHipJoint");
        CHECK(b.joints.back().name == "RThumb");
        CHECK(b.value(0, 0) == 9.3722);
        CHECK(b.value(0, 1) == 17.8693);
        CHECK(b.value(2751, 95) == -0.9244);
        CHECK(b.rotation_order(0) == "ZYX");
        const auto rot = b.rotation_channels(0);
        CHECK(rot[2] == 3);  // Zrotation first after the positions
        CHECK(rot[1] == 4);
        CHECK(rot[0] == 5);
        std::size_t end_sites = 0;
        for (const auto& j : b.joints) end_sites += j.has_end_site;
        CHECK(end_sites == 7);
    }
    SECTION("games105: CRLF line ends, 'Frame Time:   0.010000', metres") {
        const av::Bvh b = av::read_bvh(dir + "/games105_walk_forward.bvh");
        CHECK(b.joints[0].name == "RootJoint");  // no '\r' left in names
        CHECK(b.joints[1].name == "lHip");
        CHECK(b.joints[1].offset == std::array<double, 3>{0.1, -0.051395, 0.0});
        CHECK(b.value(0, 0) == -2.41779);
        CHECK(b.value(99, 62) == -1.435666);  // last row, no final line end
    }
    SECTION("sinusoidal: leaf joint without End Site, rows start with a tab, no final line end") {
        const av::Bvh b = av::read_bvh(dir + "/fairmotion_sinusoidal.bvh");
        REQUIRE(b.joints.size() == 4);
        CHECK(b.joints[3].name == "child3");
        CHECK_FALSE(b.joints[3].has_end_site);
        CHECK(b.joints[3].parent == 2);
        CHECK(b.value(0, 0) == -3.0);
        CHECK(b.value(119, 9) == -61.0);
        CHECK(b.frame_time == 1.0 / 60.0);
    }
    SECTION("bvh-python: names with ':' and tab-separated OFFSET") {
        const av::Bvh b = av::read_bvh(dir + "/bvhpython_test_freebvh.bvh");
        CHECK(b.joints[0].name == "mixamorig:Hips");
        CHECK(b.joints[1].name == "mixamorig:Spine");
        CHECK(b.joints[1].offset == std::array<double, 3>{0.0, 9.9235, -1.2273});
        CHECK(b.find_joint("mixamorig:LeftToeBase") >= 0);
        CHECK(b.joints[0].channels.size() == 6);
        CHECK(b.joints[1].channels.size() == 3);
    }
    SECTION("Bandai: 6 channels on every joint, scientific notation, 'Frames:<tab>'") {
        const av::Bvh b = av::read_bvh(dir + "/bandai1_walk_normal_001.bvh");
        CHECK(b.joints[0].name == "joint_Root");
        CHECK(b.joints[1].name == "Hips");
        for (std::size_t j = 0; j < b.joints.size(); ++j) {
            CHECK(b.joints[j].channels.size() == 6);
            CHECK(b.first_channel(j) == 6 * j);
        }
        CHECK(b.value(194, 131) == -16.693);
        CHECK(b.value(194, 128) == -5.58687e-06);
    }
}

TEST_CASE("a real BVH file formatted and parsed again is identical", "[bvh]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const RealFile& f : kRealFiles) {
        INFO(f.name);
        const av::Bvh a = av::read_bvh(dir + "/" + f.name);
        const std::string text = av::format_bvh(a);
        std::vector<std::string> warnings;
        const av::Bvh b = av::parse_bvh(text, "roundtrip.bvh", &warnings);
        CHECK(warnings.empty());
        require_same(a, b);
        CHECK(av::format_bvh(b) == text);  // stable after one pass
    }
}

TEST_CASE("BVH written with fixed decimals reads back within half a unit of the last decimal", "[bvh]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    // the CMU file prints 4 decimals: at 4 decimals the values come back as the source's
    const av::Bvh a = av::read_bvh(dir + "/fairmotion_cmu_01_01.bvh");
    const av::Bvh b4 = av::parse_bvh(av::format_bvh(a, av::BvhFormat{4}), "4.bvh");
    require_same(a, b4);
    av::Bvh computed = a;
    for (double& v : computed.values) v = v / 3.0;  // values with many digits
    const av::Bvh b6 = av::parse_bvh(av::format_bvh(computed, av::BvhFormat{6}), "6.bvh");
    REQUIRE(b6.values.size() == computed.values.size());
    double worst = 0;
    for (std::size_t i = 0; i < computed.values.size(); ++i)
        worst = std::max(worst, std::fabs(b6.values[i] - computed.values[i]));
    CHECK(worst <= 0.5e-6 * (1 + 1e-9));
    CHECK(b6.joints.size() == a.joints.size());
    CHECK(b6.frame_time == a.frame_time);
    CHECK_THROWS_AS(av::format_bvh(a, av::BvhFormat{18}), av::Error);
    CHECK_THROWS_AS(av::format_bvh(a, av::BvhFormat{-2}), av::Error);
}

TEST_CASE("write_bvh writes atomically a file read_bvh reads back identical", "[bvh]") {
    media_fixtures::TempDir tmp;
    const av::Bvh a = av::parse_bvh(kSmall, "small.bvh");
    const std::string out = tmp.file("out.bvh");
    av::write_bvh(out, a);
    require_same(a, av::read_bvh(out));
    // nothing but the output is left in the folder
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path())) {
        (void)e;
        ++n;
    }
    CHECK(n == 1);

    SECTION("an inconsistent model is refused and leaves the previous file intact") {
        av::Bvh bad = a;
        bad.values.pop_back();
        CHECK_THROWS_AS(av::write_bvh(out, bad), av::Error);
        bad = a;
        bad.channel_count = 8;
        CHECK_THROWS_AS(av::format_bvh(bad), av::Error);
        bad = a;
        bad.values[3] = std::nan("");
        CHECK_THROWS_AS(av::format_bvh(bad), av::Error);
        bad = a;
        bad.joints[1].name = "two\nlines";
        CHECK_THROWS_AS(av::format_bvh(bad), av::Error);
        require_same(a, av::read_bvh(out));
    }
}

TEST_CASE("BVH hierarchy model: channel indices, rotation order and position channels per joint", "[bvh]") {
    const av::Bvh b = av::parse_bvh(kSmall, "small.bvh");
    REQUIRE(b.joints.size() == 2);
    CHECK(b.channel_count == 9);
    CHECK(b.frames() == 2);
    CHECK(b.frame_time == 0.04);
    CHECK(b.joints[1].parent == 0);
    CHECK(b.joints[1].has_end_site);
    CHECK(b.joints[1].end_offset == std::array<double, 3>{0, -1, 0});
    CHECK(b.first_channel(1) == 6);
    CHECK(b.channel_index(1, 2) == 8);
    CHECK(b.rotation_order(0) == "ZXY");
    CHECK(b.rotation_order(1) == "ZXY");
    CHECK(b.position_channels(1) == std::array<long, 3>{-1, -1, -1});
    CHECK(b.rotation_channels(1) == std::array<long, 3>{7, 8, 6});
    CHECK(b.value(1, 8) == 6.5);
    CHECK(b.find_joint("Leg") == 1);
    CHECK(b.find_joint("Arm") == -1);
}

TEST_CASE("BVH text as exporters write it: any line ends, tabs, number forms, names, End Site forms",
          "[bvh]") {
    const av::Bvh ref = av::parse_bvh(kSmall, "small.bvh");
    const std::string lf = kSmall;

    SECTION("CRLF, CR alone and mixed line ends give the same result and the same line numbers") {
        std::string crlf, cr, mixed;
        int k = 0;
        for (char c : lf) {
            if (c == '\n') {
                crlf += "\r\n";
                cr += '\r';
                mixed += (k++ % 3 == 0) ? "\r\n" : (k % 3 == 1 ? "\r" : "\n");
            } else {
                crlf += c;
                cr += c;
                mixed += c;
            }
        }
        require_same(ref, av::parse_bvh(crlf, "a.bvh"));
        require_same(ref, av::parse_bvh(cr, "a.bvh"));
        require_same(ref, av::parse_bvh(mixed, "a.bvh"));
        std::string bad = cr;
        bad.replace(bad.find("4.5"), 3, "nan");
        CHECK_THAT(error_of(bad), Catch::Contains("walk.bvh:20:"));
    }
    SECTION("a UTF-8 byte order mark, spaces or tabs anywhere, blank lines among rows") {
        std::string t = "\xEF\xBB\xBF" + lf;
        require_same(ref, av::parse_bvh(t, "a.bvh"));
        std::string tabs = lf;
        for (char& c : tabs)
            if (c == ' ') c = '\t';
        // the JOINT name is the rest of its line and keeps nothing but the name
        require_same(ref, av::parse_bvh(tabs, "a.bvh"));
        require_same(ref,
                     av::parse_bvh(small_with_line(19, "  1 2 3\t10 20 30   1.5 2.5 3.5  \n\n"), "a.bvh"));
    }
    SECTION("numbers like .5, -.25, 1e-05, +3 and 1E+2") {
        const av::Bvh b = av::parse_bvh(small_with_line(19, ".5 -.25 1e-05 +3 1E+2 0 -0 00.0 7."), "a.bvh");
        CHECK(b.value(0, 0) == 0.5);
        CHECK(b.value(0, 1) == -0.25);
        CHECK(b.value(0, 2) == 1e-05);
        CHECK(b.value(0, 3) == 3.0);
        CHECK(b.value(0, 4) == 100.0);
        CHECK(b.value(0, 8) == 7.0);
        const av::Bvh t = av::parse_bvh(small_with_line(18, "Frame Time: .0083333"), "a.bvh");
        CHECK(t.frame_time == 1.0 / 120);  // the 120 fps that .0083333 is printed from
    }
    SECTION("joint names with spaces, ':' and '.', brace on the name's line, named End Site") {
        const auto lines = lines_of(small_with_line(6, "\tJOINT Left Leg.001:mixamo {"));
        std::string without_brace;
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (i != 6) without_brace += lines[i] + "\n";  // drop line 7, the '{'
        std::string named = without_brace;
        named.replace(named.find("End Site"), 8, "End Site LeftToe_End");
        const av::Bvh b = av::parse_bvh(named, "a.bvh");
        CHECK(b.joints[1].name == "Left Leg.001:mixamo");
        CHECK(b.joints[1].end_site_name == "LeftToe_End");
        // written back, it reads the same
        require_same(b, av::parse_bvh(av::format_bvh(b), "b.bvh"));
    }
    SECTION("6-channel non-root joints, per-joint orders, a leaf without End Site") {
        std::string s =
            small_with_line(9, "\t\tCHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation");
        std::string hier = s.substr(0, s.find("Frames:"));
        // no End Site: drop lines 10..13
        std::string no_end;
        const auto lines = lines_of(hier);
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (i < 9 || i > 12) no_end += lines[i] + "\n";
        const av::Bvh b =
            av::parse_bvh(no_end + "Frames: 1\nFrame Time: 0.1\n1 2 3 10 20 30 7 8 9 1.5 2.5 3.5", "a.bvh");
        CHECK(b.channel_count == 12);
        CHECK(b.rotation_order(0) == "ZXY");
        CHECK(b.rotation_order(1) == "XYZ");
        CHECK(b.position_channels(1) == std::array<long, 3>{6, 7, 8});
        CHECK_FALSE(b.joints[1].has_end_site);
        CHECK(b.value(0, 11) == 3.5);
    }
    SECTION("channels with fewer than three rotations and several roots") {
        const std::string two_roots =
            "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n}\n"
            "ROOT B\n{\nOFFSET 1 0 0\nCHANNELS 1 Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n1 2 3 4\n";
        const av::Bvh b = av::parse_bvh(two_roots, "a.bvh");
        REQUIRE(b.joints.size() == 2);
        CHECK(b.joints[1].parent == -1);
        CHECK(b.rotation_order(0).empty());
        CHECK(b.rotation_order(1) == "Y");
        require_same(b, av::parse_bvh(av::format_bvh(b), "b.bvh"));
    }
}

TEST_CASE("malformed BVH gives av::Error naming the file and the right line", "[bvh][robust]") {
    CHECK(error_of(kSmall).empty());

    SECTION("truncated mid-hierarchy") {
        CHECK_THAT(error_of(small_up_to_line(9)), Catch::Contains("walk.bvh:9:") && Catch::Contains("'Leg'"));
        CHECK_THAT(error_of(small_up_to_line(8, "\t\tCHANNELS 3 Zrot")), Catch::Contains("walk.bvh:9:"));
        CHECK_THAT(error_of(small_up_to_line(4, "\tCHANNELS 6 Xposition")), Catch::Contains("walk.bvh:5:"));
        CHECK_THAT(error_of(small_up_to_line(15)),
                   Catch::Contains("walk.bvh:15:") && Catch::Contains("MOTION"));
        CHECK_THAT(error_of(small_up_to_line(16)),
                   Catch::Contains("walk.bvh:16:") && Catch::Contains("Frames"));
        CHECK_THAT(error_of(small_up_to_line(17, "Frame Time:")), Catch::Contains("walk.bvh:18:"));
    }
    SECTION("truncated mid-row") {
        CHECK_THAT(error_of(small_up_to_line(19, "4 5 6 40")),
                   Catch::Contains("walk.bvh:20:") && Catch::Contains("truncated"));
        CHECK_THAT(error_of(small_up_to_line(19, "4 5 6 40 50 60 4.5 5.5 6.")), Catch::Equals(""));
        CHECK_THAT(error_of(small_up_to_line(18, "1 2 3 10 20")), Catch::Contains("walk.bvh:19:"));
    }
    SECTION("missing braces") {
        CHECK_THAT(error_of(small_with_line(7, "", true)),
                   Catch::Contains("walk.bvh:7:") && Catch::Contains("expected '{'"));
        CHECK_THAT(error_of(small_with_line(3, "", true)), Catch::Contains("walk.bvh:3:"));
        // the root's closing brace: MOTION (now line 15) arrives inside the open joint
        CHECK_THAT(error_of(small_with_line(15, "", true)),
                   Catch::Contains("walk.bvh:15:") && Catch::Contains("'}'"));
        // the End Site's: braces pair up one level off, so the root is the one left open
        CHECK_THAT(error_of(small_with_line(13, "", true)), Catch::Contains("walk.bvh:15:"));
        CHECK_THAT(error_of(small_with_line(6, "\tJOINT Leg } {")), Catch::Contains("walk.bvh:6:"));
    }
    SECTION("channel counts 0, 1000, non-numbers, unknown or repeated channel names") {
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS 0")),
                   Catch::Contains("walk.bvh:9:") && Catch::Contains("channel count of 0"));
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS 1000 Zrotation Xrotation Yrotation")),
                   Catch::Contains("walk.bvh:9:") && Catch::Contains("1000"));
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS 99999999999999999999999 Zrotation")),
                   Catch::Contains("walk.bvh:9:"));
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS -3 Zrotation")), Catch::Contains("walk.bvh:9:"));
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS three Zrotation")),
                   Catch::Contains("walk.bvh:9:"));
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS 3 Zrotation Wrotation Yrotation")),
                   Catch::Contains("walk.bvh:9:") && Catch::Contains("Wrotation"));
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS 3 Zrotation Zrotation Yrotation")),
                   Catch::Contains("walk.bvh:9:") && Catch::Contains("twice"));
        // a count larger than the names runs into the next keyword
        CHECK_THAT(error_of(small_with_line(9, "\t\tCHANNELS 4 Zrotation Xrotation Yrotation")),
                   Catch::Contains("walk.bvh:10:") && Catch::Contains("'End'"));
        CHECK_THAT(error_of(small_with_line(9, "", true)),
                   Catch::Contains("walk.bvh:13:") && Catch::Contains("no CHANNELS"));
    }
    SECTION("values that are NaN, inf, out of range or not numbers") {
        CHECK_THAT(error_of(small_with_line(20, "4 5 6 40 NaN 60 4.5 5.5 6.5")),
                   Catch::Contains("walk.bvh:20:") && Catch::Contains("'NaN'") && Catch::Contains("finite"));
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 inf")),
                   Catch::Contains("walk.bvh:19:") && Catch::Contains("'inf'"));
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 -infinity")),
                   Catch::Contains("walk.bvh:19:"));
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 1e999")),
                   Catch::Contains("walk.bvh:19:") && Catch::Contains("out of range"));
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 1.#INF")),
                   Catch::Contains("walk.bvh:19:"));
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 3,5")),
                   Catch::Contains("walk.bvh:19:"));
        CHECK_THAT(error_of(small_with_line(8, "\t\tOFFSET 0 nan 0")), Catch::Contains("walk.bvh:8:"));
        // subnormals are numbers, not errors
        CHECK(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 4e-320")).empty());
    }
    SECTION("wrong number of values on a row") {
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5")),
                   Catch::Contains("walk.bvh:19:") && Catch::Contains("8 values, expected 9"));
        CHECK_THAT(error_of(small_with_line(19, "1 2 3 10 20 30 1.5 2.5 3.5 4.5")),
                   Catch::Contains("walk.bvh:19:") && Catch::Contains("10 values"));
    }
    SECTION("absurd Frames: is a warning and allocates only what the rows need") {
        std::vector<std::string> warnings;
        const std::string t = small_with_line(17, "Frames: 999999999999");
        const av::Bvh b = av::parse_bvh(t, "walk.bvh", &warnings);
        CHECK(b.frames() == 2);
        CHECK(b.values.capacity() <= t.size());
        REQUIRE(warnings.size() == 1);
        CHECK_THAT(warnings[0], Catch::Contains("walk.bvh:17:") && Catch::Contains("999999999999"));
        CHECK_THAT(error_of(small_with_line(17, "Frames: 99999999999999999999999999")),
                   Catch::Contains("walk.bvh:17:"));
        CHECK_THAT(error_of(small_with_line(17, "Frames: -3")), Catch::Contains("walk.bvh:17:"));
        CHECK_THAT(error_of(small_with_line(17, "Frames: 2.5")), Catch::Contains("walk.bvh:17:"));
    }
    SECTION("fewer or more rows than Frames: says is a warning, not an error") {
        std::vector<std::string> warnings;
        const av::Bvh b = av::parse_bvh(small_with_line(17, "Frames: 5"), "walk.bvh", &warnings);
        CHECK(b.frames() == 2);
        REQUIRE(warnings.size() == 1);
        CHECK_THAT(warnings[0], Catch::Contains("walk.bvh:17:") && Catch::Contains("2 rows"));
        warnings.clear();
        CHECK(av::parse_bvh(small_with_line(17, "Frames: 1"), "walk.bvh", &warnings).frames() == 2);
        CHECK(warnings.size() == 1);
        // the row count is no error either without a warnings list
        CHECK(error_of(small_with_line(17, "Frames: 5")).empty());
        // but no rows at all leaves nothing to use
        CHECK_THAT(error_of(small_up_to_line(18)),
                   Catch::Contains("walk.bvh:18:") && Catch::Contains("no motion rows"));
        CHECK(av::parse_bvh(small_up_to_line(16, "Frames: 0\nFrame Time: 0.04\n"), "walk.bvh").frames() == 0);
    }
    SECTION("negative, zero, NaN or missing Frame Time") {
        CHECK_THAT(error_of(small_with_line(18, "Frame Time: -0.04")),
                   Catch::Contains("walk.bvh:18:") && Catch::Contains("positive"));
        CHECK_THAT(error_of(small_with_line(18, "Frame Time: 0")), Catch::Contains("walk.bvh:18:"));
        CHECK_THAT(error_of(small_with_line(18, "Frame Time: nan")), Catch::Contains("walk.bvh:18:"));
        CHECK_THAT(error_of(small_with_line(18, "Frame Time: inf")), Catch::Contains("walk.bvh:18:"));
        CHECK_THAT(error_of(small_with_line(18, "Frame Time:")), Catch::Contains("walk.bvh:19:"));
        CHECK_THAT(error_of(small_with_line(18, "Frame Rate: 30")), Catch::Contains("walk.bvh:18:"));
    }
    SECTION("empty, not BVH, or garbage") {
        CHECK_THAT(error_of(""), Catch::Contains("walk.bvh:1:") && Catch::Contains("empty"));
        CHECK_THAT(error_of("\n\n  \n"), Catch::Contains("walk.bvh:3:"));
        CHECK_THAT(error_of("RIFF\x01\x02WAVEfmt "),
                   Catch::Contains("walk.bvh:1:") && Catch::Contains("HIERARCHY"));
        CHECK_THAT(error_of(std::string("HIERARCHY\nROOT \x00\x01\n{", 16)), Catch::Contains("walk.bvh:"));
        CHECK_THAT(error_of("HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 1\n"), Catch::Contains("walk.bvh:2:"));
        CHECK_THAT(error_of("HIERARCHY\nROOT\n{\n"),
                   Catch::Contains("walk.bvh:2:") && Catch::Contains("name"));
    }
    SECTION("absurdly deep nesting is an error, not a stack overflow") {
        std::string t = "HIERARCHY\nROOT r\n{\nCHANNELS 1 Xrotation\n";
        for (int i = 0; i < 20000; ++i) t += "JOINT j\n{\nCHANNELS 1 Xrotation\n";
        CHECK_THAT(error_of(t), Catch::Contains("deeper"));
    }
}

TEST_CASE("BVH parser never fails other than with av::Error on truncated or mutated text", "[bvh][robust]") {
    const std::string base = kSmall;
    // every prefix: a file cut anywhere
    for (std::size_t n = 0; n <= base.size(); ++n) {
        INFO("prefix " << n);
        try {
            av::parse_bvh(base.substr(0, n), "cut.bvh");
        } catch (const av::Error& e) {
            CHECK_THAT(e.what(), Catch::StartsWith("cut.bvh:"));
        }
    }
    // random byte edits, deterministic
    std::mt19937 rng(12345);
    const char alphabet[] =
        "{} \t\n\r0123456789.-+eE:JOINTRootEndSiteCHANNELSOFFSETXYZpositionrotationMOTIONFrames";
    for (int trial = 0; trial < 3000; ++trial) {
        std::string t = base;
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int e = 0; e < edits; ++e) {
            const std::size_t at = rng() % (t.size() + 1);
            switch (rng() % 3) {
                case 0:
                    if (at < t.size()) t.erase(at, 1 + rng() % 8);
                    break;
                case 1:
                    t.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]);
                    break;
                default:
                    if (at < t.size()) t[at] = static_cast<char>(rng() % 256);
                    break;
            }
        }
        try {
            const av::Bvh b = av::parse_bvh(t, "fuzz.bvh");
            CHECK(b.values.size() == b.frames() * b.channel_count);
            av::parse_bvh(av::format_bvh(b), "again.bvh");
        } catch (const av::Error& e) {
            CHECK_THAT(e.what(), Catch::StartsWith("fuzz.bvh:"));
        }
    }
}

TEST_CASE("read_bvh names the path when the file is missing or a directory", "[bvh][robust]") {
    media_fixtures::TempDir tmp;
    CHECK_THROWS_WITH(av::read_bvh(tmp.file("nope.bvh")), Catch::Contains("nope.bvh"));
    std::filesystem::create_directory(tmp.file("dir.bvh"));
    CHECK_THROWS_WITH(av::read_bvh(tmp.file("dir.bvh")),
                      Catch::Contains("dir.bvh") && Catch::Contains("directory"));
    { std::ofstream(tmp.file("empty.bvh")); }
    CHECK_THROWS_WITH(av::read_bvh(tmp.file("empty.bvh")), Catch::Contains("empty.bvh:1:"));
}

TEST_CASE("a long BVH read in two halves gives one pass's values, precision, errors and line numbers",
          "[bvh]") {
    // 2 MB of rows (the split needs at least 1 MB), CRLF line ends, decimals that differ by
    // half: the second half prints one more digit in channel 4.
    std::string text =
        "HIERARCHY\r\nROOT Hips\r\n{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 6 Xposition Yposition Zposition "
        "Zrotation Xrotation Yrotation\r\n\tEnd Site\r\n\t{\r\n\t\tOFFSET 0 1 0\r\n\t}\r\n}\r\nMOTION\r\n";
    const std::size_t rows = 50000;
    text += "Frames: " + std::to_string(rows) + "\r\nFrame Time: 0.033333\r\n";
    const std::size_t first_row_line = 14;
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(-180.0, 180.0);
    std::vector<std::size_t> row_start;
    for (std::size_t t = 0; t < rows; ++t) {
        row_start.push_back(text.size());
        char line[256];
        std::snprintf(line, sizeof line, "%.2f %.3f %.4f %.4f %.*f 1e-0%d\r\n", u(rng), u(rng), u(rng),
                      u(rng), t < rows / 2 ? 4 : 5, u(rng), 1 + static_cast<int>(t % 3));
        text += line;
    }
    REQUIRE(text.size() > (2u << 20));  // 2 MB
    const auto read = [&](const std::string& s, unsigned threads, std::vector<int>& decimals) {
        std::vector<std::vector<float>> columns;
        std::vector<std::string> warnings;
        av::parse_bvh_columns(columns, decimals, s, "long.bvh", &warnings, threads);
        return columns;
    };
    std::vector<int> one_decimals, two_decimals;
    const auto one = read(text, 1, one_decimals);
    const auto two = read(text, 2, two_decimals);
    REQUIRE(one.size() == 6);
    CHECK(one[0].size() == rows);
    CHECK(one == two);
    CHECK(one_decimals == std::vector<int>{2, 3, 4, 4, 5, 3});
    CHECK(two_decimals == one_decimals);

    // An error in either half is the error one pass reports, on the same line.
    for (const std::size_t bad : {std::size_t{100}, rows / 2 + 500, rows - 1}) {
        std::string broken = text;
        broken.replace(row_start[bad], 4, "x.5 ");
        std::string messages[2];
        for (unsigned threads : {1u, 2u}) {
            try {
                std::vector<int> d;
                read(broken, threads, d);
                FAIL("no error");
            } catch (const av::Error& e) {
                messages[threads - 1] = e.what();
            }
        }
        INFO(messages[0]);
        CHECK(messages[0] == messages[1]);
        CHECK(messages[0].find("long.bvh:" + std::to_string(first_row_line + bad) + ":") == 0);
    }
    // A short last row is still "the last row", a short row in the middle "row N".
    std::string short_last = text.substr(0, row_start[rows - 1]) + "1 2 3\r\n";
    std::string short_middle = text;
    short_middle.replace(row_start[rows / 2 + 3], row_start[rows / 2 + 4] - row_start[rows / 2 + 3],
                         "1 2 3\r\n");
    for (const std::string* s : {&short_last, &short_middle}) {
        std::string messages[2];
        for (unsigned threads : {1u, 2u}) {
            try {
                std::vector<int> d;
                read(*s, threads, d);
                FAIL("no error");
            } catch (const av::Error& e) {
                messages[threads - 1] = e.what();
            }
        }
        CHECK(messages[0] == messages[1]);
    }
}

TEST_CASE("a Frame Time printed with a few decimals reads as the common rate it rounds from", "[bvh]") {
    const auto frame_time = [](const std::string& printed) {
        return av::parse_bvh(small_with_line(18, "Frame Time: " + printed), "walk.bvh").frame_time;
    };
    CHECK(frame_time("0.033333") == 1.0 / 30);
    CHECK(frame_time(".0083333") == 1.0 / 120);
    CHECK(frame_time("0.008333") == 1.0 / 120);
    CHECK(frame_time("0.041708") == 1001.0 / 24000);
    CHECK(frame_time("0.033367") == 1001.0 / 30000);
    CHECK(frame_time("0.0333") == 1.0 / 30);
    // Too far from every common rate for its printed digits, or not plain decimals: as written.
    CHECK(frame_time("0.033") == 1.0 / 30);
    CHECK(frame_time("0.0333330") == 0.033333);
    CHECK(frame_time("0.0345") == 0.0345);
    CHECK(frame_time("3.3333e-2") == 3.3333e-2);
    // A 9 s clip at 30 fps written by a 6-decimal tool lasts 9 s, not 8.99991 s.
    CHECK(270 * frame_time("0.033333") == Approx(9.0).epsilon(1e-15));
}
