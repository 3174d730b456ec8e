#include "av/markers_csv.hpp"

#include <cerrno>
#include <cstdlib>

#include "av/error.hpp"
#include "av/text_file.hpp"
#include "warp/error.hpp"

namespace av {

namespace {

bool is_separator(char c) { return c == ',' || c == ';' || c == '\t' || c == ' '; }

// Two numbers separated by one separator run; false for anything else.
bool parse_pair(const std::string& line, double& a, double& b) {
    const char* p = line.c_str();
    char* end = nullptr;
    errno = 0;
    a = std::strtod(p, &end);
    if (end == p || errno) return false;
    p = end;
    bool sep = false;
    while (*p && is_separator(*p)) {
        sep = true;
        ++p;
    }
    if (!sep) return false;
    const char* q = p;
    b = std::strtod(q, &end);
    if (end == q || errno) return false;
    p = end;
    while (*p == ' ' || *p == '\t' || *p == ',' || *p == ';') ++p;
    return *p == '\0';
}

std::string trimmed(const std::string& s) {
    std::size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
    return s.substr(a, b - a);
}

}  // namespace

std::vector<warp::Marker> read_markers_csv(const std::string& path) {
    const std::string text = read_text_file(path);
    std::vector<warp::Marker> markers;
    std::size_t line_no = 0, pos = 0;
    bool first_content = true;
    while (pos <= text.size()) {
        std::size_t end = text.find_first_of("\r\n", pos);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(pos, end - pos);
        ++line_no;
        if (end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n') ++end;
        pos = end + 1;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        line = trimmed(line);
        if (line.empty()) continue;
        double a = 0, b = 0;
        if (!parse_pair(line, a, b)) {
            if (first_content) {  // a header such as "in_s,ref_s"
                first_content = false;
                continue;
            }
            throw Error(path + ":" + std::to_string(line_no) + ": expected two numbers 'in_s,ref_s', got '" +
                        line + "'");
        }
        first_content = false;
        markers.push_back({a, b, line_no});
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
