#pragma once
// Shared pieces of the plain-text motion readers (BVH, CSV): line ends as real files write them
// (LF, CRLF, CR alone, mixed), locale-free number parsing, and quoting of untrusted text for
// one-line error messages.
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>

#include <fast_float/fast_float.h>

namespace av {
namespace text {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
inline bool is_line_end(char c) { return c == '\n' || c == '\r'; }
inline bool is_space(char c) { return is_blank(c) || is_line_end(c); }

// Excel and some Windows exporters start text files with a UTF-8 byte order mark.
inline std::string_view skip_bom(std::string_view s) {
    if (s.size() >= 3 && s[0] == '\xEF' && s[1] == '\xBB' && s[2] == '\xBF') s.remove_prefix(3);
    return s;
}

// Moves `pos` past one line end at `pos` (CRLF counts once); returns false if there was none.
inline bool consume_line_end(std::string_view s, std::size_t& pos) {
    if (pos >= s.size()) return false;
    if (s[pos] == '\r') {
        ++pos;
        if (pos < s.size() && s[pos] == '\n') ++pos;
        return true;
    }
    if (s[pos] == '\n') {
        ++pos;
        return true;
    }
    return false;
}

inline std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

inline bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

// Untrusted text inside an error message: short, one line, printable.
inline std::string quote(std::string_view s, std::size_t max_chars = 40) {
    std::string out = "'";
    static const char hex[] = "0123456789abcdef";
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i == max_chars) {
            out += "...";
            break;
        }
        const auto c = static_cast<unsigned char>(s[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    out += "'";
    return out;
}

enum class NumberStatus { ok, not_a_number, out_of_range, not_finite };

// Parses the whole of `token` as a decimal double ("-.5", "1e-05", "+3" all accepted), in the
// C locale whatever the process locale is.
inline NumberStatus parse_double(std::string_view token, double& value) {
    const char* first = token.data();
    const char* last = token.data() + token.size();
    // fast_float (like from_chars) refuses a leading '+', which some exporters write.
    if (first != last && *first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
    if (first == last) return NumberStatus::not_a_number;
    const auto r = fast_float::from_chars(first, last, value);
    if (r.ec != std::errc() || r.ptr != last) return NumberStatus::not_a_number;
    if (std::isfinite(value)) return NumberStatus::ok;  // subnormals and underflow to 0 included
    // Infinity from digits is a number too large for a double; "inf" and "nan" are written so.
    const char c = *first == '-' ? (last - first > 1 ? first[1] : '-') : *first;
    return (c >= '0' && c <= '9') || c == '.' ? NumberStatus::out_of_range : NumberStatus::not_finite;
}

inline const char* describe(NumberStatus s) {
    switch (s) {
        case NumberStatus::ok:
            return "a number";
        case NumberStatus::not_a_number:
            return "not a number";
        case NumberStatus::out_of_range:
            return "out of range for a double";
        case NumberStatus::not_finite:
            return "not a finite number";
    }
    return "not a number";
}

// Shortest text that reads back as exactly `v` (C locale).
inline void append_double(std::string& out, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

// `v` with exactly `decimals` digits after the point (0..17), C locale.
inline void append_fixed(std::string& out, double v, int decimals) {
    char buf[400];  // the largest finite double has 309 integer digits
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    out.append(buf, r.ptr);
}

}  // namespace text
}  // namespace av
