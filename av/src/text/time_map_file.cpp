#include "av/time_map_file.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

#include <nlohmann/json.hpp>

#include "av/error.hpp"
#include "av/text_file.hpp"
#include "text/csv_lines.hpp"
#include "text/text_scan.hpp"
#include "warp/error.hpp"

namespace av {
namespace {

// Splits "a,b" / "a;b" / "a\tb" / "a b" into exactly two fields.
bool split_pair(std::string_view line, std::string_view& a, std::string_view& b) {
    auto sep = line.find_first_of(",;\t");
    if (sep == std::string_view::npos) {
        sep = line.find(' ');
        if (sep == std::string_view::npos) return false;
    }
    a = line.substr(0, sep);
    b = text::trim(line.substr(sep + 1));
    return b.find_first_of(",;\t ") == std::string_view::npos;
}

std::string format_number(double v) {
    char buf[64];
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, ptr) : std::to_string(v);
}

std::string lowercase_extension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return ext;
}

std::size_t line_of_offset(std::string_view text, std::size_t offset) {
    std::size_t line = 1;
    for (std::size_t i = 0; i < offset && i < text.size(); ++i)
        if (text[i] == '\n') ++line;
    return line;
}

}  // namespace

std::vector<warp::TimePoint> parse_time_points_csv(std::string_view text, const std::string& path) {
    std::vector<warp::TimePoint> points;
    text::CsvLines lines(text, text::Comments::anywhere);
    for (text::CsvRecord r; lines.next(r);) {
        std::string_view a, b;
        double in = 0.0, out = 0.0;
        if (split_pair(r.text, a, b) && text::parse_finite(a, in) && text::parse_finite(b, out)) {
            points.push_back({in, out});
        } else if (!r.first) {  // the first may be a header
            throw Error(text::record_where(path, r) + "expected two numbers 'input_s,output_s', got '" +
                        std::string(r.text) + "'");
        }
    }
    if (points.empty()) throw Error(path + ": no time pairs found (expected lines 'input_s,output_s')");
    return points;
}

std::vector<warp::TimePoint> parse_time_points_json(std::string_view text, const std::string& path) {
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw Error(path + ":" + std::to_string(line_of_offset(text, e.byte > 0 ? e.byte - 1 : 0)) +
                    ": invalid JSON");
    } catch (const nlohmann::json::exception&) {
        // e.g. a number too large for a double: nlohmann reports it as out_of_range.
        throw Error(path + ": invalid JSON (a number out of range)");
    }
    if (!doc.is_object() || !doc.contains("points") || !doc["points"].is_array())
        throw Error(path + ": expected an object with \"points\": [[input_s, output_s], ...]");
    std::vector<warp::TimePoint> points;
    std::size_t index = 0;
    for (const auto& p : doc["points"]) {
        ++index;
        if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
            throw Error(path + ": point " + std::to_string(index) +
                        " is not a pair of numbers [input_s, output_s]");
        const double in = p[0].get<double>(), out = p[1].get<double>();
        if (!std::isfinite(in) || !std::isfinite(out))
            throw Error(path + ": point " + std::to_string(index) + " is not finite");
        points.push_back({in, out});
    }
    if (points.empty()) throw Error(path + ": \"points\" is empty");
    return points;
}

std::vector<warp::TimePoint> read_time_points_csv(const std::string& path) {
    return parse_time_points_csv(read_text_file(path), path);
}

std::vector<warp::TimePoint> read_time_points_json(const std::string& path) {
    return parse_time_points_json(read_text_file(path), path);
}

std::vector<warp::TimePoint> read_time_points(const std::string& path) {
    return lowercase_extension(path) == "json" ? read_time_points_json(path) : read_time_points_csv(path);
}

warp::TimeMap read_time_map(const std::string& path, double input_seconds, double output_seconds) {
    auto points = read_time_points(path);
    try {
        return warp::TimeMap::from_points(std::move(points), input_seconds, output_seconds);
    } catch (const warp::Error& e) {
        throw Error(path + ": " + e.what());
    }
}

std::string time_map_to_csv(const warp::TimeMap& map) {
    std::string text = "input_s,output_s\n";
    for (const auto& p : map.points())
        text += format_number(p.input_seconds) + "," + format_number(p.output_seconds) + "\n";
    return text;
}

std::string time_map_to_json(const warp::TimeMap& map) {
    nlohmann::json doc;
    doc["format"] = "tfwarp-timemap";
    doc["version"] = 1;
    doc["input_seconds"] = map.input_seconds();
    doc["output_seconds"] = map.output_seconds();
    auto points = nlohmann::json::array();
    for (const auto& p : map.points()) points.push_back({p.input_seconds, p.output_seconds});
    doc["points"] = std::move(points);
    return doc.dump() + "\n";
}

void write_time_map_csv(const std::string& path, const warp::TimeMap& map) {
    write_text_file(path, time_map_to_csv(map));
}

void write_time_map_json(const std::string& path, const warp::TimeMap& map) {
    write_text_file(path, time_map_to_json(map));
}

void write_time_map(const std::string& path, const warp::TimeMap& map) {
    if (lowercase_extension(path) == "json")
        write_time_map_json(path, map);
    else
        write_time_map_csv(path, map);
}

}  // namespace av
