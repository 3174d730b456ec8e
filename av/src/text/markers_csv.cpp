#include "av/markers_csv.hpp"

#include <string_view>

#include "av/error.hpp"
#include "av/text_file.hpp"
#include "text/csv_lines.hpp"
#include "warp/error.hpp"

namespace av {

namespace {

// Two numbers with a run of separators (comma, semicolon, tab, space) between them, and
// nothing but separators after them; false for anything else.
bool parse_pair(std::string_view line, std::vector<std::string_view>& fields, double& a, double& b) {
    text::split_fields(line, ",; \t", fields);
    std::size_t second = 1;
    while (second < fields.size() && fields[second].empty()) ++second;
    if (fields.size() < 2 || second == fields.size()) return false;
    for (std::size_t k = second + 1; k < fields.size(); ++k)
        if (!fields[k].empty()) return false;
    return text::parse_finite(fields[0], a) && text::parse_finite(fields[second], b);
}

}  // namespace

std::vector<warp::Marker> read_markers_csv(const std::string& path) {
    return parse_markers_csv(read_text_file(path), path);
}

std::vector<warp::Marker> parse_markers_csv(std::string_view text, const std::string& path) {
    std::vector<warp::Marker> markers;
    std::vector<std::string_view> fields;
    text::CsvLines lines(text, text::Comments::anywhere);
    for (text::CsvRecord r; lines.next(r);) {
        double a = 0, b = 0;
        if (parse_pair(r.text, fields, a, b)) {
            markers.push_back({a, b, r.line});
        } else if (!r.first) {  // the first may be a header such as "in_s,ref_s"
            throw Error(text::record_where(path, r) + "expected two numbers 'in_s,ref_s', got '" +
                        std::string(r.text) + "'");
        }
    }
    if (markers.empty()) throw Error(path + ": no markers (expected lines 'in_s,ref_s')");
    return markers;
}

warp::TimeMap read_marker_time_map(const std::string& path, double in_seconds, double ref_seconds,
                                   const warp::MarkerLimits& limits) {
    const std::vector<warp::Marker> markers = read_markers_csv(path);
    try {
        return warp::time_map_from_markers(markers, in_seconds, ref_seconds, limits);
    } catch (const warp::Error& e) {
        std::string msg = e.what();
        const std::string prefix = "line ";
        if (msg.compare(0, prefix.size(), prefix) == 0) {
            const auto colon = msg.find(':');
            throw Error(path + ":" + msg.substr(prefix.size(), colon - prefix.size()) + msg.substr(colon));
        }
        throw Error(path + ": " + msg);
    }
}

}  // namespace av
