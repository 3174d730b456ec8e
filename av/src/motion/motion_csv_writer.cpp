// CSV parameter-track writer: what the reader reads back to the same table.
#include "av/error.hpp"
#include "av/motion_csv.hpp"
#include "av/text_file.hpp"
#include "text/text_scan.hpp"

#include <cmath>

namespace av {

namespace {

void append_name(std::string& out, const std::string& n, bool first) {
    bool needs_quotes = n != std::string(text::trim(n)) || (first && !n.empty() && n[0] == '#');
    for (char c : n) {
        if (text::is_line_end(c)) throw Error("CSV: column name " + text::quote(n) + " has a line break");
        if (c == ',' || c == '"' || c == ';' || c == '\t') needs_quotes = true;
    }
    if (!needs_quotes) {
        out += n;
        return;
    }
    out += '"';
    for (char c : n) {
        if (c == '"') out += '"';
        out += c;
    }
    out += '"';
}

}  // namespace

std::string format_motion_csv(const CurveTable& t) {
    if (t.names.empty()) throw Error("CSV: no curves to write");
    if (t.columns.size() != t.names.size())
        throw Error("CSV: " + std::to_string(t.names.size()) + " names but " +
                    std::to_string(t.columns.size()) + " columns");
    const std::size_t rows = t.frames();
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
        if (t.names[c].empty() || text::iequals(t.names[c], "time"))
            throw Error("CSV: curve " + std::to_string(c + 1) + " cannot be named " +
                        text::quote(t.names[c]));
        if (t.columns[c].size() != rows)
            throw Error("CSV: column " + text::quote(t.names[c]) + " has " +
                        std::to_string(t.columns[c].size()) + " values, the first has " +
                        std::to_string(rows));
        for (double v : t.columns[c])
            if (!std::isfinite(v))
                throw Error("CSV: column " + text::quote(t.names[c]) + " has a non-finite value");
    }
    if (t.had_time_column && !(t.rate > 0 && std::isfinite(t.rate) && std::isfinite(t.start_time)))
        throw Error("CSV: a time column needs a positive rate and a finite start time");

    std::string out;
    out.reserve((rows + 1) * (t.names.size() + 1) * 12);
    bool first = true;
    if (t.had_time_column) {
        out += "time";
        first = false;
    }
    for (const std::string& n : t.names) {
        if (!first) out += ',';
        append_name(out, n, first);
        first = false;
    }
    out += '\n';
    for (std::size_t r = 0; r < rows; ++r) {
        first = true;
        if (t.had_time_column) {
            text::append_double(out, t.start_time + static_cast<double>(r) / t.rate);
            first = false;
        }
        for (const auto& col : t.columns) {
            if (!first) out += ',';
            text::append_double(out, col[r]);
            first = false;
        }
        out += '\n';
    }
    return out;
}

void write_motion_csv(const std::string& path, const CurveTable& t) {
    write_text_file(path, format_motion_csv(t));
}

}  // namespace av
