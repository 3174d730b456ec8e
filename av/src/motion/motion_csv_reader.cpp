// CSV parameter-track reader: one record per line, so every problem has a line number.
#include "av/error.hpp"
#include "av/frame_time_limits.hpp"
#include "av/motion_csv.hpp"
#include "av/text_file.hpp"
#include "text/text_scan.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace av {

namespace {

using text::quote;

class CsvParser {
public:
    CsvParser(std::string_view text, const std::string& name, std::vector<std::string>* warnings)
        : s_(text::skip_bom(text)), name_(name), warnings_(warnings) {}

    CurveTable parse(double caller_rate) {
        if (caller_rate != 0 && !(caller_rate > 0 && std::isfinite(caller_rate)))
            throw Error(name_ + ": rate must be a positive number of frames per second");
        if (caller_rate != 0 && !frame_seconds_in_range(1.0 / caller_rate))
            throw Error(name_ + ": a frame rate of " + std::to_string(caller_rate) +
                        " puts the frame time outside " + frame_seconds_range_text());
        std::vector<std::string> header;
        std::size_t header_line = 0;
        while (next_record()) {
            if (header_line == 0) {
                header_line = line_;
                pick_delimiter();
                split(header);
                continue;
            }
            split(fields_);
            if (fields_.size() != header.size())
                fail(line_, "row has " + std::to_string(fields_.size()) + " fields, the header has " +
                                std::to_string(header.size()));
            for (std::size_t c = 0; c < fields_.size(); ++c) {
                double v = 0;
                const std::string_view f = text::trim(fields_[c]);
                if (f.empty()) fail(line_, "empty value in column " + quote(header[c]));
                const text::NumberStatus st = text::parse_double(f, v);
                if (st != text::NumberStatus::ok)
                    fail(line_,
                         "column " + quote(header[c]) + " value " + quote(f) + " is " + text::describe(st));
                data_.push_back(v);
            }
            row_lines_.push_back(line_);
        }
        if (header_line == 0) fail(line_, "empty file, expected a header row of column names");
        return build(header, header_line, caller_rate);
    }

private:
    [[noreturn]] void fail(std::size_t line, const std::string& message) const {
        throw Error(name_ + ":" + std::to_string(line) + ": " + message);
    }

    // Moves to the next line that holds a record; rec_ is its text, line_ its number.
    bool next_record() {
        while (pos_ < s_.size()) {
            if (started_) {
                // step over the previous record's line end
                if (text::consume_line_end(s_, pos_)) ++line_;
            }
            started_ = true;
            const std::size_t start = pos_;
            while (pos_ < s_.size() && !text::is_line_end(s_[pos_])) ++pos_;
            const std::string_view rec = s_.substr(start, pos_ - start);
            const std::string_view t = text::trim(rec);
            if (t.empty() || t[0] == '#') continue;
            rec_ = rec;
            return true;
        }
        return false;
    }

    void pick_delimiter() {
        bool in_quotes = false;
        for (char c : rec_) {
            if (c == '"') in_quotes = !in_quotes;
            if (in_quotes) continue;
            if (c == ',' || c == ';' || c == '\t') {
                delim_ = c;
                return;
            }
        }
        delim_ = ',';  // a single column
    }

    void split(std::vector<std::string>& out) {
        out.clear();
        std::string field;
        std::size_t i = 0;
        for (;;) {
            field.clear();
            while (i < rec_.size() && text::is_blank(rec_[i]) && rec_[i] != delim_) ++i;
            if (i < rec_.size() && rec_[i] == '"') {
                ++i;
                for (;;) {
                    if (i >= rec_.size()) fail(line_, "unterminated quote");
                    if (rec_[i] == '"') {
                        if (i + 1 < rec_.size() && rec_[i + 1] == '"') {
                            field += '"';
                            i += 2;
                            continue;
                        }
                        ++i;
                        break;
                    }
                    field += rec_[i++];
                }
                while (i < rec_.size() && text::is_blank(rec_[i]) && rec_[i] != delim_) ++i;
                if (i < rec_.size() && rec_[i] != delim_)
                    fail(line_, "unexpected " + quote(rec_.substr(i, 1)) + " after a quoted field");
            } else {
                while (i < rec_.size() && rec_[i] != delim_) field += rec_[i++];
                field = std::string(text::trim(field));
            }
            out.push_back(field);
            if (i >= rec_.size()) break;
            ++i;  // the delimiter
        }
    }

    CurveTable build(const std::vector<std::string>& header, std::size_t header_line, double caller_rate) {
        CurveTable t;
        long time_col = -1;
        std::unordered_set<std::string> seen;
        for (std::size_t c = 0; c < header.size(); ++c) {
            if (header[c].empty()) fail(header_line, "column " + std::to_string(c + 1) + " has no name");
            if (!seen.insert(header[c]).second)
                fail(header_line, "duplicate column name " + quote(header[c]));
            if (text::iequals(header[c], "time")) {
                if (time_col >= 0) fail(header_line, "more than one time column");
                time_col = static_cast<long>(c);
            } else {
                t.names.push_back(header[c]);
            }
        }
        if (t.names.empty()) fail(header_line, "no curve columns besides time");
        const std::size_t ncol = header.size();
        const std::size_t rows = row_lines_.size();
        if (rows == 0) fail(line_, "no data rows after the header");

        t.columns.assign(t.names.size(), std::vector<double>(rows));
        for (std::size_t r = 0, k = 0; r < rows; ++r) {
            for (std::size_t c = 0, out = 0; c < ncol; ++c, ++k) {
                if (static_cast<long>(c) == time_col) continue;
                t.columns[out++][r] = data_[k];
            }
        }

        t.had_time_column = time_col >= 0;
        if (time_col < 0) {
            if (caller_rate <= 0) fail(header_line, "no 'time' column: give the frame rate");
            t.rate = caller_rate;
            return t;
        }
        const auto time_at = [&](std::size_t r) {
            return data_[r * ncol + static_cast<std::size_t>(time_col)];
        };
        t.start_time = time_at(0);
        if (rows == 1) {
            if (caller_rate <= 0)
                fail(row_lines_[0], "one row: the time column cannot give a rate; give the frame rate");
            t.rate = caller_rate;
            return t;
        }
        std::vector<double> steps(rows - 1);
        for (std::size_t r = 1; r < rows; ++r) {
            steps[r - 1] = time_at(r) - time_at(r - 1);
            if (!(steps[r - 1] > 0))
                fail(row_lines_[r], "time does not increase (" + std::to_string(time_at(r - 1)) + " then " +
                                        std::to_string(time_at(r)) + ")");
        }
        // The median step is the track's own; a step far from it is a dropped or doubled frame.
        // Times printed with few decimals jitter around the true step, far less than a quarter.
        std::vector<double> sorted = steps;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
        const double median = sorted[sorted.size() / 2];
        for (std::size_t r = 1; r < rows; ++r)
            if (std::fabs(steps[r - 1] - median) > 0.25 * median)
                fail(row_lines_[r], "uneven time step " + std::to_string(steps[r - 1]) +
                                        " s (the track's step is " + std::to_string(median) +
                                        " s); resample the track to a constant rate");
        // All steps agree: the mean over the whole span is the most accurate rate.
        const double step = (time_at(rows - 1) - time_at(0)) / static_cast<double>(rows - 1);
        t.rate = 1.0 / step;
        if (!std::isfinite(t.rate)) fail(row_lines_[1], "time steps too small to give a frame rate");
        if (!frame_seconds_in_range(step))
            fail(row_lines_[1],
                 "time step " + std::to_string(step) + " s is outside " + frame_seconds_range_text());
        if (caller_rate > 0 && std::fabs(caller_rate - t.rate) > 0.01 * t.rate && warnings_)
            warnings_->push_back(name_ + ":" + std::to_string(header_line) + ": the time column gives " +
                                 std::to_string(t.rate) + " frames per second, not the " +
                                 std::to_string(caller_rate) + " given; using the time column");
        return t;
    }

    std::string_view s_;
    const std::string& name_;
    std::vector<std::string>* warnings_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
    bool started_ = false;
    std::string_view rec_;
    char delim_ = ',';
    std::vector<std::string> fields_;
    std::vector<double> data_;            // rows x header columns, row-major
    std::vector<std::size_t> row_lines_;  // line of each data row
};

}  // namespace

CurveTable parse_motion_csv(std::string_view text, const std::string& name_for_errors, double rate,
                            std::vector<std::string>* warnings) {
    return CsvParser(text, name_for_errors, warnings).parse(rate);
}

CurveTable read_motion_csv(const std::string& path, double rate, std::vector<std::string>* warnings) {
    return parse_motion_csv(read_text_file(path, kMotionFileMaxBytes), path, rate, warnings);
}

}  // namespace av
