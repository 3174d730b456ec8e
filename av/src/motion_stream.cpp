#include "av/path_extension.hpp"
#include "av/motion_stream.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <cmath>

#include <nlohmann/json.hpp>

#include "av/error.hpp"
#include "av/text_file.hpp"

namespace av {

namespace {

// The double whose shortest decimal is the float's shortest decimal: 0.1f is written "0.1",
// not "0.100000001490116".
double float_as_short_double(float v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

}  // namespace

warp::SkeletonChannels skeleton_channels(const Bvh& bvh) {
    warp::SkeletonChannels s;
    s.column_count = bvh.channel_count;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
        const BvhJoint& bj = bvh.joints[j];
        warp::JointChannels jc;
        jc.name = bj.name;
        jc.parent = bj.parent;
        jc.offset = bj.offset;
        jc.rotation_order = bvh.rotation_order(j);
        jc.rotation_columns = bvh.rotation_channels(j);
        jc.position_columns = bvh.position_channels(j);
        s.joints.push_back(std::move(jc));
    }
    return s;
}

MotionStream motion_from_bvh(Bvh bvh) {
    MotionStream m;
    m.format = MotionFormat::Bvh;
    const std::size_t frames = bvh.frames();
    m.raw = warp::make_track(bvh.channel_count, frames, 1.0 / bvh.frame_time);
    for (std::size_t t = 0; t < frames; ++t)
        for (std::size_t c = 0; c < bvh.channel_count; ++c) m.raw.channels[c][t] = static_cast<float>(bvh.value(t, c));
    m.skeleton = skeleton_channels(bvh);
    bvh.values.clear();
    bvh.values.shrink_to_fit();
    m.bvh = std::move(bvh);
    return m;
}

MotionStream read_motion(const std::string& path, double csv_rate, std::vector<std::string>* warnings) {
    const std::string ext = lowercase_extension(path);
    if (ext == "bvh") return motion_from_bvh(parse_bvh(read_text_file(path), path, warnings));
    if (ext == "csv") {
        MotionStream m;
        m.format = MotionFormat::Csv;
        CurveTable t = parse_motion_csv(read_text_file(path), path, csv_rate, warnings);
        m.raw = warp::make_track(t.columns.size(), t.frames(), t.rate);
        for (std::size_t c = 0; c < t.columns.size(); ++c)
            for (std::size_t i = 0; i < t.frames(); ++i) m.raw.channels[c][i] = static_cast<float>(t.columns[c][i]);
        m.skeleton.column_count = t.columns.size();
        t.columns.clear();
        m.csv = std::move(t);
        return m;
    }
    throw Error(path + ": not a motion file (expected .bvh or .csv)");
}

std::string format_motion(const MotionStream& like, const warp::Track& raw) {
    const std::size_t frames = raw.frames();
    if (like.format == MotionFormat::Bvh) {
        if (raw.channel_count() != like.bvh.channel_count)
            throw Error("internal error: " + std::to_string(raw.channel_count()) + " channels for a BVH of " +
                        std::to_string(like.bvh.channel_count));
        Bvh b = like.bvh;
        b.values.resize(frames * b.channel_count);
        for (std::size_t t = 0; t < frames; ++t)
            for (std::size_t c = 0; c < b.channel_count; ++c) {
                // Values come back from float: print them as the float they are (shortest
                // decimal of the float), not as its longer double expansion.
                b.value(t, c) = float_as_short_double(raw.channels[c][t]);
            }
        return format_bvh(b);
    }
    CurveTable t = like.csv;
    if (raw.channel_count() != t.names.size())
        throw Error("internal error: " + std::to_string(raw.channel_count()) + " channels for a CSV of " +
                    std::to_string(t.names.size()) + " curves");
    t.columns.assign(raw.channel_count(), std::vector<double>(frames));
    for (std::size_t c = 0; c < raw.channel_count(); ++c)
        for (std::size_t i = 0; i < frames; ++i) t.columns[c][i] = float_as_short_double(raw.channels[c][i]);
    return format_motion_csv(t);
}

void write_motion(const std::string& path, const MotionStream& like, const warp::Track& raw) {
    write_text_file(path, format_motion(like, raw));
}

std::vector<std::pair<std::string, std::vector<std::string>>> read_joint_groups_json(const std::string& path) {
    nlohmann::ordered_json j;
    try {
        j = nlohmann::ordered_json::parse(read_text_file(path));
    } catch (const nlohmann::json::exception& e) {
        throw Error(path + ": not valid JSON (" + e.what() + ")");
    }
    if (j.is_object() && j.contains("groups")) j = j["groups"];
    if (!j.is_object()) throw Error(path + ": expected an object of groups {\"name\": [\"joint\", ...]}");
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (!it.value().is_array()) throw Error(path + ": group '" + it.key() + "' must be a list of joint names");
        std::vector<std::string> names;
        for (const auto& v : it.value()) {
            if (!v.is_string()) throw Error(path + ": group '" + it.key() + "' holds something that is not a joint name");
            names.push_back(v.get<std::string>());
        }
        out.emplace_back(it.key(), std::move(names));
    }
    if (out.empty()) throw Error(path + ": no groups");
    return out;
}

}  // namespace av
