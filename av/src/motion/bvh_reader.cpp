// BVH reader. The hierarchy is read token by token (any whitespace, any line end); the motion
// rows line by line, so a row with the wrong number of values is caught on its own line.
// Nothing is sized from the `Frames:` header: rows are counted as they are read.
#include "av/bvh.hpp"

#include "av/error.hpp"
#include "av/frame_time_limits.hpp"
#include "av/text_file.hpp"
#include "motion/frame_time_snap.hpp"
#include "text/number_text.hpp"
#include "text/text_scan.hpp"
#include "warp/thread_pool.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <future>
#include <unordered_set>

namespace av {

namespace {

using text::quote;

constexpr std::size_t kMaxDepth = 1000;  // deeper nesting is garbage, not a skeleton

bool parse_channel_name(std::string_view t, BvhChannel& c) {
    static const char* const names[] = {"Xposition", "Yposition", "Zposition",
                                        "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i) {
        if (text::iequals(t, names[i])) {
            c = static_cast<BvhChannel>(i);
            return true;
        }
    }
    return false;
}

class BvhParser {
public:
    BvhParser(std::string_view text, const std::string& name, std::vector<std::string>* warnings)
        : s_(text::skip_bom(text)), name_(name), warnings_(warnings) {}

    // columns: null to keep the values in b.values (doubles, row-major); otherwise they go
    // there as floats, one vector per channel, and b.values stays empty.
    // decimals (with columns): per channel, the most digits after the point a value printed.
    Bvh parse(std::vector<std::vector<float>>* columns = nullptr, std::vector<int>* decimals = nullptr,
              unsigned threads = 1) {
        columns_ = columns;
        decimals_ = decimals;
        threads_ = threads;
        Bvh b;
        std::string_view t = token();
        if (t.empty()) fail(eof_line(), "empty file, expected HIERARCHY");
        if (!text::iequals(t, "HIERARCHY")) fail(tok_line_, "expected HIERARCHY, found " + quote(t));
        for (;;) {
            t = token();
            if (t.empty()) fail(eof_line(), "file ended before MOTION");
            if (text::iequals(t, "ROOT")) {
                read_joint_tree(b);
            } else if (text::iequals(t, "MOTION")) {
                break;
            } else {
                fail(tok_line_, "expected ROOT or MOTION, found " + quote(t));
            }
        }
        if (b.joints.empty()) fail(tok_line_, "MOTION before any ROOT joint");
        for (const BvhJoint& j : b.joints) b.channel_count += j.channels.size();
        read_motion(b);
        return b;
    }

private:
    [[noreturn]] void fail(std::size_t line, const std::string& message) const {
        throw Error(name_ + ":" + std::to_string(line) + ": " + message);
    }
    // The last line that has text: a final line end does not start a line of its own.
    std::size_t eof_line() const {
        const bool ends_with_break = !s_.empty() && text::is_line_end(s_.back());
        return ends_with_break && line_ > 1 ? line_ - 1 : line_;
    }
    void warn(std::size_t line, const std::string& message) const {
        if (warnings_) warnings_->push_back(name_ + ":" + std::to_string(line) + ": " + message);
    }

    void skip_space() {
        while (pos_ < s_.size()) {
            const char c = s_[pos_];
            if (text::is_blank(c)) {
                ++pos_;
            } else if (text::consume_line_end(s_, pos_)) {
                ++line_;
            } else {
                break;
            }
        }
    }

    // Next whitespace-separated token; empty at end of text. tok_line_ is its line.
    std::string_view token() {
        skip_space();
        tok_line_ = line_;
        const std::size_t start = pos_;
        while (pos_ < s_.size() && !text::is_space(s_[pos_])) ++pos_;
        return s_.substr(start, pos_ - start);
    }

    // The rest of the current line, trimmed; the line end is left for the next token().
    std::string_view rest_of_line() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && !text::is_line_end(s_[pos_])) ++pos_;
        return text::trim(s_.substr(start, pos_ - start));
    }

    // A name that runs to the end of its line; a trailing " {" opens the block on that line.
    std::string_view name_and_brace(bool& brace) {
        std::string_view n = rest_of_line();
        brace = false;
        if (!n.empty() && n.back() == '{') {
            n.remove_suffix(1);
            n = text::trim(n);
            brace = true;
        }
        // A brace inside a name is a missing line break or garbage, never a real name.
        if (n.find_first_of("{}") != std::string_view::npos)
            fail(line_, "unexpected brace in the name " + quote(n));
        return n;
    }

    void expect_open_brace(bool already, const std::string& what) {
        if (already) return;
        const std::string_view t = token();
        if (t.empty()) fail(eof_line(), "file ended, expected '{' after " + what);
        if (t != "{") fail(tok_line_, "expected '{' after " + what + ", found " + quote(t));
    }

    double number(const char* what) {
        const std::string_view t = token();
        if (t.empty()) fail(eof_line(), std::string("file ended, expected ") + what);
        double v = 0;
        const text::NumberStatus st = text::parse_double(t, v);
        if (st != text::NumberStatus::ok)
            fail(tok_line_,
                 std::string("expected ") + what + ", found " + quote(t) + " (" + text::describe(st) + ")");
        return v;
    }

    void read_offset(std::array<double, 3>& out) {
        for (double& v : out) v = number("an OFFSET value");
    }

    // Reads one joint (its name is next on the line) and everything nested in it, iteratively
    // so that deep garbage nesting cannot overflow the stack.
    void read_joint_tree(Bvh& b) {
        std::vector<std::size_t> open;  // joints whose '}' is still to come
        auto start_joint = [&](int parent, const char* keyword) {
            const std::size_t kw_line = tok_line_;
            bool brace = false;
            const std::string_view n = name_and_brace(brace);
            if (n.empty()) fail(kw_line, std::string(keyword) + " without a name");
            if (open.size() >= kMaxDepth)
                fail(kw_line, "joints nested deeper than " + std::to_string(kMaxDepth));
            BvhJoint j;
            j.name.assign(n.data(), n.size());
            j.parent = parent;
            if (!names_.insert(j.name).second) warn(kw_line, "duplicate joint name " + quote(j.name));
            b.joints.push_back(std::move(j));
            open.push_back(b.joints.size() - 1);
            expect_open_brace(brace, std::string(keyword) + " " + quote(n));
        };
        start_joint(-1, "ROOT");
        std::vector<char> offset_seen(1, 0), channels_seen(1, 0);

        while (!open.empty()) {
            BvhJoint& j = b.joints[open.back()];
            const std::string_view t = token();
            if (t.empty()) fail(eof_line(), "file ended inside joint " + quote(j.name) + " (missing '}')");
            if (text::iequals(t, "OFFSET")) {
                if (offset_seen.back()) fail(tok_line_, "second OFFSET in joint " + quote(j.name));
                offset_seen.back() = 1;
                read_offset(j.offset);
            } else if (text::iequals(t, "CHANNELS")) {
                if (channels_seen.back()) fail(tok_line_, "second CHANNELS in joint " + quote(j.name));
                channels_seen.back() = 1;
                read_channels(j);
            } else if (text::iequals(t, "JOINT")) {
                const int parent = static_cast<int>(open.back());
                start_joint(parent, "JOINT");
                offset_seen.push_back(0);
                channels_seen.push_back(0);
            } else if (text::iequals(t, "End")) {
                read_end_site(j);
            } else if (t == "}") {
                if (!channels_seen.back())
                    fail(tok_line_, "joint " + quote(j.name) + " has no CHANNELS line");
                open.pop_back();
                offset_seen.pop_back();
                channels_seen.pop_back();
            } else if (text::iequals(t, "MOTION") || text::iequals(t, "ROOT")) {
                fail(tok_line_, "expected '}' to close joint " + quote(j.name) + " before " + quote(t));
            } else {
                fail(tok_line_, "unexpected " + quote(t) + " in joint " + quote(j.name));
            }
        }
    }

    void read_channels(BvhJoint& j) {
        const std::size_t kw_line = tok_line_;
        const std::string_view t = token();
        if (t.empty()) fail(eof_line(), "file ended, expected a channel count");
        long long n = -1;
        const auto r = std::from_chars(t.data(), t.data() + t.size(), n);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size())
            fail(tok_line_, "expected a channel count, found " + quote(t));
        if (n < 1 || n > 6)
            fail(kw_line, "joint " + quote(j.name) + " has a channel count of " + std::string(t) +
                              " (a joint has 1 to 6 channels)");
        unsigned seen = 0;
        for (long long i = 0; i < n; ++i) {
            const std::string_view c = token();
            if (c.empty()) fail(eof_line(), "file ended, expected a channel name");
            BvhChannel ch{};
            if (!parse_channel_name(c, ch))
                fail(tok_line_, "expected a channel name (Xposition ... Zrotation), found " + quote(c) +
                                    " (CHANNELS " + std::string(t) + " for joint " + quote(j.name) + ")");
            const unsigned bit = 1u << static_cast<unsigned>(ch);
            if (seen & bit) fail(tok_line_, "channel " + quote(c) + " twice in joint " + quote(j.name));
            seen |= bit;
            j.channels.push_back(ch);
        }
    }

    void read_end_site(BvhJoint& j) {
        const std::size_t kw_line = tok_line_;
        if (j.has_end_site) fail(kw_line, "second End Site in joint " + quote(j.name));
        bool brace = false;
        std::string_view n = name_and_brace(brace);
        // "End Site" is the usual spelling; a few exporters name the site after "Site".
        if (n.size() >= 4 && text::iequals(n.substr(0, 4), "Site") &&
            (n.size() == 4 || text::is_blank(n[4]))) {
            n = text::trim(n.substr(4));
        }
        j.has_end_site = true;
        j.end_site_name.assign(n.data(), n.size());
        expect_open_brace(brace, "End Site of joint " + quote(j.name));
        for (bool offset_seen = false;;) {
            const std::string_view t = token();
            if (t.empty())
                fail(eof_line(), "file ended inside End Site of joint " + quote(j.name) + " (missing '}')");
            if (t == "}") break;
            if (text::iequals(t, "OFFSET") && !offset_seen) {
                offset_seen = true;
                read_offset(j.end_offset);
            } else {
                fail(tok_line_, "unexpected " + quote(t) + " in End Site of joint " + quote(j.name));
            }
        }
    }

    // "Frames:", "Frames :" or "Frames:120"; returns the text after the colon if joined.
    std::string_view header_label(std::string_view word, const char* expected_what) {
        std::string_view t = token();
        if (t.empty()) fail(eof_line(), std::string("file ended, expected ") + expected_what);
        if (t.size() >= word.size() && text::iequals(t.substr(0, word.size()), word)) {
            std::string_view rest = t.substr(word.size());
            if (rest.empty()) {
                const std::size_t save_pos = pos_, save_line = line_;
                const std::string_view colon = token();
                if (colon.size() >= 1 && colon[0] == ':') return colon.substr(1);
                pos_ = save_pos;
                line_ = save_line;
                return {};
            }
            if (rest[0] == ':') return rest.substr(1);
        }
        fail(tok_line_, std::string("expected ") + expected_what + ", found " + quote(t));
    }

    void read_motion(Bvh& b) {
        // Frames:
        std::string_view t = header_label("Frames", "'Frames:'");
        const std::size_t frames_line = tok_line_;
        if (t.empty()) t = token();
        if (t.empty()) fail(eof_line(), "file ended, expected the frame count after 'Frames:'");
        std::uint64_t header_frames = 0;
        {
            const auto r = std::from_chars(t.data(), t.data() + t.size(), header_frames);
            if (r.ec != std::errc() || r.ptr != t.data() + t.size())
                fail(tok_line_, "expected a whole number of frames after 'Frames:', found " + quote(t));
        }
        // Frame Time:
        t = token();
        if (!text::iequals(t, "Frame")) {
            if (t.empty()) fail(eof_line(), "file ended, expected 'Frame Time:'");
            fail(tok_line_, "expected 'Frame Time:', found " + quote(t));
        }
        t = header_label("Time", "'Frame Time:'");
        if (t.empty()) t = token();
        if (t.empty()) fail(eof_line(), "file ended, expected the frame time after 'Frame Time:'");
        const std::size_t time_line = tok_line_;
        double ft = 0;
        const text::NumberStatus st = text::parse_double(t, ft);
        if (st != text::NumberStatus::ok)
            fail(time_line,
                 "expected the frame time in seconds, found " + quote(t) + " (" + text::describe(st) + ")");
        if (!(ft > 0)) fail(time_line, "frame time must be positive, found " + quote(t));
        if (!frame_seconds_in_range(ft))
            fail(time_line, "frame time " + quote(t) + " is outside " + frame_seconds_range_text());
        b.frame_time = snap_frame_time(ft, t);
        if (!text::trim(rest_of_line()).empty()) fail(time_line, "unexpected text after the frame time");
        if (text::consume_line_end(s_, pos_)) ++line_;

        const std::size_t rows = read_rows(b, header_frames);

        if (rows == 0 && header_frames > 0)
            fail(eof_line(), "no motion rows (header says " + std::to_string(header_frames) + " frames)");
        if (rows != header_frames)
            warn(frames_line, "header says " + std::to_string(header_frames) + " frames but the file has " +
                                  std::to_string(rows) + " rows; using " + std::to_string(rows));
    }

    // Where the values go: b.values as doubles, or one float vector per channel.
    struct DoubleRows {
        std::vector<double>& values;
        void reserve(std::size_t values_hint, std::size_t) { values.reserve(values_hint); }
        void add(std::size_t, double v, int) { values.push_back(v); }
    };
    struct FloatColumns {
        std::vector<std::vector<float>>& columns;
        std::vector<int>& decimals;
        void reserve(std::size_t values_hint, std::size_t cc) {
            for (auto& c : columns) c.reserve(values_hint / cc);
        }
        // The float nearest to the double, as a Track made from b.values holds it.
        void add(std::size_t column, double v, int d) {
            columns[column].push_back(static_cast<float>(v));
            decimals[column] = std::max(decimals[column], d);
        }
    };

    std::size_t read_rows(Bvh& b, std::uint64_t header_frames) {
        const std::size_t cc = b.channel_count;
        // The header is a hint only up to what the text can hold: a value takes at least two
        // bytes (digit and separator).
        const std::uint64_t text_bound = static_cast<std::uint64_t>(s_.size() - pos_) / 2 + 1;
        const auto hint =
            static_cast<std::size_t>(header_frames > text_bound / cc ? text_bound : header_frames * cc);
        if (!columns_) {
            DoubleRows sink{b.values};
            sink.reserve(hint, cc);
            return read_rows_into(sink, cc, s_.size(), 0);
        }
        columns_->assign(cc, {});
        std::vector<int> unused;
        std::vector<int>& decimals = decimals_ ? *decimals_ : unused;
        decimals.assign(cc, 0);
        FloatColumns sink{*columns_, decimals};
        sink.reserve(hint, cc);
        const std::size_t split = threads_ > 1 ? row_split() : s_.size();
        if (split == s_.size()) return read_rows_into(sink, cc, s_.size(), 0);

        // Two threads: the rows after `split` (a line start) into columns of their own, lines
        // counted from there; then appended. An error there is found again by reading on from
        // `split` here, so that its line and row numbers are those of one pass.
        std::vector<std::vector<float>> second_columns(cc);
        std::vector<int> second_decimals(cc, 0);
        FloatColumns second_sink{second_columns, second_decimals};
        second_sink.reserve(
            static_cast<std::size_t>(static_cast<double>(hint) * static_cast<double>(s_.size() - split) /
                                     static_cast<double>(s_.size() - pos_)),
            cc);
        BvhParser second(s_, name_, nullptr);
        second.pos_ = split;
        std::size_t second_rows = 0;
        bool second_ok = false;
        std::size_t rows = 0;
        {
            // Joined at the end of the block, also when this thread's half fails.
            warp::ThreadPool helper(1);
            std::future<void> second_done = helper.submit([&](unsigned) {
                try {
                    second_rows = second.read_rows_into(second_sink, cc, s_.size(), 0);
                    second_ok = true;
                } catch (...) {}
            });
            rows = read_rows_into(sink, cc, split, 0);
            second_done.wait();
        }
        if (!second_ok) return rows + read_rows_into(sink, cc, s_.size(), rows);
        for (std::size_t c = 0; c < cc; ++c) {
            (*columns_)[c].insert((*columns_)[c].end(), second_columns[c].begin(), second_columns[c].end());
            std::vector<float>().swap(second_columns[c]);
            decimals[c] = std::max(decimals[c], second_decimals[c]);
        }
        line_ += second.line_ - 1;
        pos_ = s_.size();
        return rows + second_rows;
    }

    // A line start near the middle of the rows, or the end of the text when they are too short
    // to be worth a second thread or have no LF.
    std::size_t row_split() const {
        constexpr std::size_t kMinBytes = 1 << 20;
        if (s_.size() - pos_ < kMinBytes) return s_.size();
        const std::size_t lf = s_.find('\n', pos_ + (s_.size() - pos_) / 2);
        return lf == std::string_view::npos || lf + 1 >= s_.size() ? s_.size() : lf + 1;
    }

    // Rows from pos_ up to `stop` (a line start or the end of the text); row numbers in
    // messages count on from first_row. Returns the rows read.
    template <class Sink>
    std::size_t read_rows_into(Sink& sink, std::size_t cc, std::size_t stop, std::size_t first_row) {
        const char* const base = s_.data();
        const char* p = base + pos_;
        const char* const end = base + stop;
        const char* const text_end = base + s_.size();
        std::size_t row = first_row;
        while (p < end) {
            std::size_t n = 0;
            for (;;) {
                while (p < end && text::is_blank(*p)) ++p;
                if (p == end || *p == '\n' || *p == '\r') break;
                double v;
                int decimals = 0;
                // Numbers as from_chars reads them; anything else (a leading '+') by the careful
                // path that also names errors.
                const char* q = text::parse_number(p, end, v, decimals);
                if (q && (q == end || text::is_space(*q)) && std::isfinite(v)) {
                    if (n < cc) sink.add(n, v, decimals);
                    p = q;
                } else {
                    const char* start = p;
                    p = slow_value(v, p, end, row, n);
                    if (n < cc) sink.add(n, v, text::printed_decimals(start, p));
                }
                ++n;
            }
            if (n != 0 && n != cc) {
                const bool last = (p == text_end) || only_space(p, text_end);
                fail(line_, (last ? "last row" : "row " + std::to_string(row + 1)) + " has " +
                                std::to_string(n) + " values, expected " + std::to_string(cc) +
                                (last && n < cc ? " (file truncated?)" : ""));
            }
            if (n != 0) ++row;
            if (p < end) {
                std::size_t i = static_cast<std::size_t>(p - base);
                text::consume_line_end(s_, i);
                p = base + i;
                ++line_;
            }
        }
        pos_ = stop;
        return row - first_row;
    }

    static bool only_space(const char* p, const char* end) {
        for (; p < end; ++p)
            if (!text::is_space(*p)) return false;
        return true;
    }

    // A value parse_number refused: a leading '+', or a real error to report.
    const char* slow_value(double& v, const char* p, const char* end, std::size_t row, std::size_t n) {
        const char* q = p;
        while (q < end && !text::is_space(*q)) ++q;
        const std::string_view t(p, static_cast<std::size_t>(q - p));
        v = 0;
        const text::NumberStatus st = text::parse_double(t, v);
        if (st != text::NumberStatus::ok)
            fail(line_, "row " + std::to_string(row + 1) + " value " + std::to_string(n + 1) + " is " +
                            quote(t) + ": " + text::describe(st));
        return q;
    }

    std::string_view s_;
    std::vector<std::vector<float>>* columns_ = nullptr;
    std::vector<int>* decimals_ = nullptr;
    unsigned threads_ = 1;
    const std::string& name_;
    std::vector<std::string>* warnings_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
    std::size_t tok_line_ = 1;
    std::unordered_set<std::string> names_;
};

}  // namespace

const char* bvh_channel_name(BvhChannel c) {
    switch (c) {
        case BvhChannel::Xposition:
            return "Xposition";
        case BvhChannel::Yposition:
            return "Yposition";
        case BvhChannel::Zposition:
            return "Zposition";
        case BvhChannel::Xrotation:
            return "Xrotation";
        case BvhChannel::Yrotation:
            return "Yrotation";
        case BvhChannel::Zrotation:
            return "Zrotation";
    }
    return "?";
}

std::size_t Bvh::first_channel(std::size_t joint) const {
    std::size_t c = 0;
    for (std::size_t i = 0; i < joint && i < joints.size(); ++i) c += joints[i].channels.size();
    return c;
}

std::size_t Bvh::channel_index(std::size_t joint, std::size_t k) const { return first_channel(joint) + k; }

std::string Bvh::rotation_order(std::size_t joint) const {
    std::string order;
    for (BvhChannel c : joints.at(joint).channels)
        if (is_rotation(c)) order += static_cast<char>('X' + channel_axis(c));
    return order;
}

namespace {

// Per axis X, Y, Z: the column of the joint's channel of that axis for which `kind` holds, -1
// where it has none.
std::array<long, 3> axis_columns(const Bvh& b, std::size_t joint, std::size_t first,
                                 bool (*kind)(BvhChannel)) {
    std::array<long, 3> out{-1, -1, -1};
    const auto& ch = b.joints.at(joint).channels;
    for (std::size_t k = 0; k < ch.size(); ++k)
        if (kind(ch[k])) out[static_cast<std::size_t>(channel_axis(ch[k]))] = static_cast<long>(first + k);
    return out;
}

}  // namespace

std::array<long, 3> Bvh::position_channels(std::size_t joint) const {
    return axis_columns(*this, joint, first_channel(joint), is_position);
}

std::array<long, 3> Bvh::rotation_channels(std::size_t joint) const {
    return axis_columns(*this, joint, first_channel(joint), is_rotation);
}

std::array<long, 3> Bvh::position_channels(std::size_t joint, std::size_t first) const {
    return axis_columns(*this, joint, first, is_position);
}

std::array<long, 3> Bvh::rotation_channels(std::size_t joint, std::size_t first) const {
    return axis_columns(*this, joint, first, is_rotation);
}

long Bvh::find_joint(std::string_view name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<long>(i);
    return -1;
}

Bvh parse_bvh(std::string_view text, const std::string& name_for_errors, std::vector<std::string>* warnings) {
    return BvhParser(text, name_for_errors, warnings).parse();
}

Bvh parse_bvh_columns(std::vector<std::vector<float>>& columns, std::string_view text,
                      const std::string& name_for_errors, std::vector<std::string>* warnings) {
    return BvhParser(text, name_for_errors, warnings).parse(&columns);
}

Bvh parse_bvh_columns(std::vector<std::vector<float>>& columns, std::vector<int>& decimals,
                      std::string_view text, const std::string& name_for_errors,
                      std::vector<std::string>* warnings, unsigned threads) {
    return BvhParser(text, name_for_errors, warnings).parse(&columns, &decimals, threads);
}

Bvh read_bvh(const std::string& path, std::vector<std::string>* warnings) {
    const std::string data = read_text_file(path, kMotionFileMaxBytes);
    return parse_bvh(data, path, warnings);
}

}  // namespace av
