#include "av/motion_clip.hpp"
#include "av/path_extension.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <future>

#include <nlohmann/json.hpp>

#include "av/error.hpp"
#include "av/mapped_file.hpp"
#include "av/text_file.hpp"
#include "text/number_text.hpp"
#include "warp/thread_pool.hpp"

namespace av {

namespace {

void check_bvh_channels(const MotionClip& like, const warp::Track& raw) {
    if (raw.channel_count() != like.bvh.channel_count)
        throw Error("internal error: " + std::to_string(raw.channel_count()) + " channels for a BVH of " +
                    std::to_string(like.bvh.channel_count));
}

// Rows [first, last) of `raw` as BVH motion text into `out` (room for
// (last - first) x channels x (kMaxShortestChars + 1) chars); returns the end. Channel c with
// decimals[c] digits after the point, or where that is -1 as the float it is (its shortest
// decimal: 0.1f is "0.1", not "0.100000001490116"). `rows` is scratch for the block
// in row order: reading 183 channels a value at a time each defeats the prefetcher, copying a
// block of each channel first does not.
char* format_bvh_rows(char* out, std::vector<float>& rows, const std::vector<const float*>& columns,
                      const std::vector<signed char>& decimals, std::size_t first, std::size_t last) {
    const std::size_t cc = columns.size(), n = last - first;
    rows.resize(n * cc);
    for (std::size_t c = 0; c < cc; ++c) {
        const float* column = columns[c] + first;
        for (std::size_t t = 0; t < n; ++t) rows[t * cc + c] = column[t];
    }
    for (std::size_t t = 0; t < n; ++t) {
        const float* row = rows.data() + t * cc;
        char* end = text::write_row(out, row, decimals.data(), cc, '\n');
        if (!end) {
            std::size_t c = 0;
            while (std::isfinite(row[c])) ++c;
            throw Error("BVH: frame " + std::to_string(first + t) + " channel " + std::to_string(c) +
                        " is not finite");
        }
        out = end;
    }
    return out;
}

// Rows per block: about 64 KB of values, so the block's text stays in cache on its way out.
std::size_t rows_per_block(std::size_t channels) {
    return std::max<std::size_t>(1, 16384 / std::max<std::size_t>(1, channels));
}

// Digits after the point per channel for text::write_row: like.decimals plus the margin, or
// -1 (shortest text) where that is more than write_fixed writes or nothing is known.
std::vector<signed char> written_decimals(const MotionClip& like, std::size_t channels) {
    std::vector<signed char> d(channels, -1);
    if (like.decimals.size() != channels) return d;
    for (std::size_t c = 0; c < channels; ++c) {
        const int want = like.decimals[c] + kExtraDecimals;
        if (like.decimals[c] >= 0 && want <= text::kMaxFixedDecimals) d[c] = static_cast<signed char>(want);
    }
    return d;
}

std::vector<const float*> column_pointers(const warp::Track& raw) {
    std::vector<const float*> columns;
    for (const auto& ch : raw.channels) columns.push_back(ch.data());
    return columns;
}

}  // namespace

warp::SkeletonChannels skeleton_channels(const Bvh& bvh) {
    warp::SkeletonChannels s;
    s.column_count = bvh.channel_count;
    std::size_t first = 0;  // the joint's first column
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
        const BvhJoint& bj = bvh.joints[j];
        warp::JointChannels jc;
        jc.name = bj.name;
        jc.parent = bj.parent;
        jc.offset = bj.offset;
        jc.rotation_order = bvh.rotation_order(j);
        jc.rotation_columns = bvh.rotation_channels(j, first);
        jc.position_columns = bvh.position_channels(j, first);
        first += bj.channels.size();
        s.joints.push_back(std::move(jc));
    }
    return s;
}

MotionClip motion_from_bvh(Bvh bvh) {
    MotionClip m;
    m.format = MotionFormat::Bvh;
    const std::size_t frames = bvh.frames();
    m.raw = warp::make_track(bvh.channel_count, frames, 1.0 / bvh.frame_time);
    for (std::size_t t = 0; t < frames; ++t)
        for (std::size_t c = 0; c < bvh.channel_count; ++c)
            m.raw.channels[c][t] = static_cast<float>(bvh.value(t, c));
    m.skeleton = skeleton_channels(bvh);
    bvh.values.clear();
    bvh.values.shrink_to_fit();
    m.bvh = std::move(bvh);
    return m;
}

MotionClip read_motion(const std::string& path, double csv_rate, std::vector<std::string>* warnings,
                       unsigned threads) {
    const std::string ext = lowercase_extension(path);
    if (ext == "bvh") {
        // Straight into float channels; the text is gone before the stream is built.
        MotionClip m;
        m.format = MotionFormat::Bvh;
        {
            const MappedTextFile file(path);
            m.bvh = parse_bvh_columns(m.raw.channels, m.decimals, file.text(), path, warnings, threads);
        }
        m.raw.rate = 1.0 / m.bvh.frame_time;
        m.skeleton = skeleton_channels(m.bvh);
        for (const warp::JointChannels& j : m.skeleton.joints) {
            int most = -1;
            for (long c : j.rotation_columns)
                if (c >= 0) most = std::max(most, m.decimals[c]);
            for (long c : j.rotation_columns)
                if (c >= 0) m.decimals[c] = most;
        }
        return m;
    }
    if (ext == "csv") {
        MotionClip m;
        m.format = MotionFormat::Csv;
        CurveTable t = parse_motion_csv(read_text_file(path, kMotionFileMaxBytes), path, csv_rate, warnings);
        m.raw = warp::make_track(t.columns.size(), t.frames(), t.rate);
        for (std::size_t c = 0; c < t.columns.size(); ++c)
            for (std::size_t i = 0; i < t.frames(); ++i)
                m.raw.channels[c][i] = static_cast<float>(t.columns[c][i]);
        m.skeleton.column_count = t.columns.size();
        t.columns.clear();
        m.csv = std::move(t);
        return m;
    }
    throw Error(path + ": not a motion file (expected .bvh or .csv)");
}

std::string format_motion(const MotionClip& like, const warp::Track& raw) {
    const std::size_t frames = raw.frames();
    if (like.format == MotionFormat::Bvh) {
        check_bvh_channels(like, raw);
        std::string out = format_bvh_header(like.bvh, frames);
        const std::vector<const float*> columns = column_pointers(raw);
        const std::vector<signed char> decimals = written_decimals(like, columns.size());
        const std::size_t block = rows_per_block(columns.size());
        std::vector<char> buffer(block * columns.size() * (text::kMaxShortestChars + 1));
        std::vector<float> rows;
        for (std::size_t t = 0; t < frames; t += block) {
            char* end =
                format_bvh_rows(buffer.data(), rows, columns, decimals, t, std::min(frames, t + block));
            out.append(buffer.data(), end);
        }
        return out;
    }
    CurveTable t = like.csv;
    if (raw.channel_count() != t.names.size())
        throw Error("internal error: " + std::to_string(raw.channel_count()) + " channels for a CSV of " +
                    std::to_string(t.names.size()) + " curves");
    t.columns.assign(raw.channel_count(), std::vector<double>(frames));
    for (std::size_t c = 0; c < raw.channel_count(); ++c)
        for (std::size_t i = 0; i < frames; ++i)
            t.columns[c][i] = text::shortest_decimal_value(raw.channels[c][i]);
    return format_motion_csv(t);
}

void check_motion_output_extension(const std::string& path, MotionFormat format) {
    const char* want = format == MotionFormat::Bvh ? "bvh" : "csv";
    if (lowercase_extension(path) != want)
        throw Error(path + ": the motion is written in the input's format: name the output ." + want);
}

void write_motion(const std::string& path, const MotionClip& like, const warp::Track& raw) {
    write_motion(path, like, raw, 1);
}

namespace {

// What write_motion needs to format rows and write them to a file in blocks.
struct RowWriter {
    TextFileWriter& out;
    std::size_t header_chars;
    std::size_t frames;
    std::vector<const float*> columns;
    std::vector<signed char> decimals;
    std::size_t block;  // rows per block

    std::size_t block_chars() const { return block * columns.size() * (text::kMaxShortestChars + 1); }

    // Rows [first, last) into `text` (room for block_chars() a block), in blocks; returns the
    // end of the text.
    char* format(char* text, std::vector<float>& rows, std::size_t first, std::size_t last) const {
        char* p = text;
        for (std::size_t t = first; t < last; t += block)
            p = format_bvh_rows(p, rows, columns, decimals, t, std::min(last, t + block));
        return p;
    }

    // The disk space of the whole text, reserved once the first rows show what a row takes
    // (a reservation past the end is given back at the commit).
    void reserve_like(std::size_t first_chars, std::size_t first_frames) const {
        if (first_frames < frames && first_frames > 0)
            out.reserve(header_chars + static_cast<unsigned long long>(static_cast<double>(first_chars) /
                                                                       static_cast<double>(first_frames) *
                                                                       static_cast<double>(frames)));
    }
};

void write_rows_on_one_thread(const RowWriter& w) {
    std::vector<char> buffer(w.block_chars());
    std::vector<float> rows;
    for (std::size_t t = 0; t < w.frames; t += w.block) {
        const std::size_t last = std::min(w.frames, t + w.block);
        const char* end = w.format(buffer.data(), rows, t, last);
        if (t == 0) w.reserve_like(static_cast<std::size_t>(end - buffer.data()), last);
        w.out.write(buffer.data(), end);
    }
}

// `threads` workers format runs of blocks, run i into slot i % (2 threads) once run
// i - 2 threads has left it, while this thread writes the runs in order: the text is the same
// for any thread count and the kernel's copy of the text overlaps the formatting.
void write_rows_on_threads(const RowWriter& w, unsigned threads) {
    constexpr std::size_t kBlocksPerRun = 4;
    const std::size_t run_frames = w.block * kBlocksPerRun;
    const std::size_t run_count = (w.frames + run_frames - 1) / run_frames;
    struct Slot {
        std::vector<char> text;
        std::vector<float> rows;
        char* end = nullptr;
    };
    std::vector<Slot> slots(2 * std::size_t{threads});
    std::deque<std::future<void>> formatting;  // runs written + 0, 1, ... in order
    // Declared after the slots: on an error its workers finish before the slots go.
    warp::ThreadPool pool(threads);
    std::size_t written = 0;
    const auto write_next = [&] {
        formatting.front().get();  // rethrows a formatting error
        formatting.pop_front();
        const Slot& s = slots[written % slots.size()];
        if (written == 0)
            w.reserve_like(static_cast<std::size_t>(s.end - s.text.data()), std::min(w.frames, run_frames));
        w.out.write(s.text.data(), s.end);
        ++written;
    };
    for (std::size_t i = 0; i < run_count; ++i) {
        if (formatting.size() == slots.size()) write_next();
        Slot& s = slots[i % slots.size()];
        formatting.push_back(pool.submit([&w, &s, i, run_frames](unsigned) {
            if (s.text.empty()) s.text.resize(w.block_chars() * kBlocksPerRun);
            const std::size_t first = i * run_frames;
            s.end = w.format(s.text.data(), s.rows, first, std::min(w.frames, first + run_frames));
        }));
    }
    while (!formatting.empty()) write_next();
}

}  // namespace

void write_motion(const std::string& path, const MotionClip& like, const warp::Track& raw, unsigned threads) {
    check_motion_output_extension(path, like.format);
    if (like.format != MotionFormat::Bvh) {
        write_text_file(path, format_motion(like, raw));
        return;
    }
    // Block by block: a long motion's text (hundreds of MB) is never held whole. The same
    // text as format_motion.
    check_bvh_channels(like, raw);
    const std::size_t frames = raw.frames();
    const std::string header = format_bvh_header(like.bvh, frames);
    TextFileWriter out(path);
    out.write(header);
    const std::vector<const float*> columns = column_pointers(raw);
    const RowWriter w{out,
                      header.size(),
                      frames,
                      columns,
                      written_decimals(like, columns.size()),
                      rows_per_block(columns.size())};
    if (threads <= 1)
        write_rows_on_one_thread(w);
    else
        write_rows_on_threads(w, threads);
    out.commit();
}

std::vector<std::pair<std::string, std::vector<std::string>>> read_joint_groups_json(
    const std::string& path) {
    return parse_joint_groups_json(read_text_file(path), path);
}

std::vector<std::pair<std::string, std::vector<std::string>>> parse_joint_groups_json(
    std::string_view text, const std::string& path) {
    nlohmann::ordered_json j;
    try {
        j = nlohmann::ordered_json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw Error(path + ": not valid JSON (" + e.what() + ")");
    }
    if (j.is_object() && j.contains("groups")) j = j["groups"];
    if (!j.is_object()) throw Error(path + ": expected an object of groups {\"name\": [\"joint\", ...]}");
    std::vector<std::pair<std::string, std::vector<std::string>>> out;
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (!it.value().is_array())
            throw Error(path + ": group '" + it.key() + "' must be a list of joint names");
        std::vector<std::string> names;
        for (const auto& v : it.value()) {
            if (!v.is_string())
                throw Error(path + ": group '" + it.key() + "' holds something that is not a joint name");
            names.push_back(v.get<std::string>());
        }
        if (names.empty()) throw Error(path + ": group '" + it.key() + "' names no joints");
        out.emplace_back(it.key(), std::move(names));
    }
    if (out.empty()) throw Error(path + ": no groups");
    return out;
}

}  // namespace av
