// BVH writer: the hierarchy as the model holds it, values in shortest round-trip form so that
// reading the output gives back exactly the same doubles.
#include "av/bvh.hpp"
#include "av/error.hpp"
#include "av/text_file.hpp"
#include "text/number_text.hpp"
#include "text/text_scan.hpp"

#include <algorithm>
#include <cmath>

namespace av {

namespace {

// Everything but the values: joints, their order and channels, frame time.
void check_structure(const Bvh& b) {
    if (b.joints.empty()) throw Error("BVH: no joints to write");
    std::size_t cc = 0;
    for (std::size_t i = 0; i < b.joints.size(); ++i) {
        const BvhJoint& j = b.joints[i];
        const auto bad_name = [](const std::string& n) {
            for (char c : n)
                if (text::is_line_end(c)) return true;
            return n != std::string(text::trim(n)) || n.find_first_of("{}") != std::string::npos;
        };
        if (j.name.empty() || bad_name(j.name))
            throw Error("BVH: joint " + std::to_string(i) +
                        " has a name that cannot be written: " + text::quote(j.name));
        if (bad_name(j.end_site_name))
            throw Error("BVH: End Site of joint " + text::quote(j.name) +
                        " has a name that cannot be written");
        // Depth-first order: a parent comes before its children and is still "open" on the
        // path from the previous joint, which parent < i alone does not guarantee.
        if (j.parent >= static_cast<int>(i) || (i == 0 && j.parent != -1) || j.parent < -1)
            throw Error("BVH: joint " + text::quote(j.name) + " has parent index " +
                        std::to_string(j.parent) + " (joints must be in depth-first order)");
        if (j.channels.empty() || j.channels.size() > 6)
            throw Error("BVH: joint " + text::quote(j.name) + " has " + std::to_string(j.channels.size()) +
                        " channels (1 to 6 can be written)");
        for (double v : j.offset)
            if (!std::isfinite(v))
                throw Error("BVH: joint " + text::quote(j.name) + " has a non-finite OFFSET");
        for (double v : j.end_offset)
            if (!std::isfinite(v))
                throw Error("BVH: joint " + text::quote(j.name) + " has a non-finite End Site OFFSET");
        cc += j.channels.size();
    }
    // Parents must lie on the current depth-first path.
    std::vector<int> path;
    for (std::size_t i = 0; i < b.joints.size(); ++i) {
        const int p = b.joints[i].parent;
        while (!path.empty() && path.back() != p) path.pop_back();
        if (p != -1 && path.empty())
            throw Error("BVH: joint " + text::quote(b.joints[i].name) + " is not in depth-first order");
        path.push_back(static_cast<int>(i));
    }
    if (cc != b.channel_count)
        throw Error("BVH: channel_count is " + std::to_string(b.channel_count) + " but the joints have " +
                    std::to_string(cc) + " channels");
    if (!(b.frame_time > 0) || !std::isfinite(b.frame_time))
        throw Error("BVH: frame time must be positive and finite");
}

void check_writable(const Bvh& b) {
    check_structure(b);
    const std::size_t cc = b.channel_count;
    if (b.values.size() % cc != 0)
        throw Error("BVH: " + std::to_string(b.values.size()) + " values is not a whole number of " +
                    std::to_string(cc) + "-channel frames");
    for (std::size_t i = 0; i < b.values.size(); ++i)
        if (!std::isfinite(b.values[i]))
            throw Error("BVH: frame " + std::to_string(i / cc) + " channel " + std::to_string(i % cc) +
                        " is not finite");
}

void append_offset(std::string& out, const std::array<double, 3>& o) {
    out += "OFFSET";
    for (double v : o) {
        out += ' ';
        text::append_double(out, v);
    }
    out += '\n';
}

// The hierarchy and the MOTION header for `frames` frames; b is checked by the caller.
std::string header_text(const Bvh& b, std::size_t frames, std::size_t reserve_for_rows) {
    std::string out;
    out.reserve(reserve_for_rows + b.joints.size() * 128 + 64);
    out += "HIERARCHY\n";

    const auto indent = [&](std::size_t depth) { out.append(depth, '\t'); };
    std::vector<std::size_t> path;  // open joints, root first
    const auto close_to = [&](int parent) {
        while (!path.empty() && static_cast<int>(path.back()) != parent) {
            const BvhJoint& j = b.joints[path.back()];
            if (j.has_end_site) {
                const std::size_t d = path.size();
                indent(d);
                out += j.end_site_name.empty() ? "End Site\n" : "End Site " + j.end_site_name + "\n";
                indent(d);
                out += "{\n";
                indent(d + 1);
                append_offset(out, j.end_offset);
                indent(d);
                out += "}\n";
            }
            path.pop_back();
            indent(path.size());
            out += "}\n";
        }
    };
    for (std::size_t i = 0; i < b.joints.size(); ++i) {
        const BvhJoint& j = b.joints[i];
        close_to(j.parent);
        const std::size_t d = path.size();
        indent(d);
        out += j.parent < 0 ? "ROOT " : "JOINT ";
        out += j.name;
        out += '\n';
        indent(d);
        out += "{\n";
        indent(d + 1);
        append_offset(out, j.offset);
        indent(d + 1);
        out += "CHANNELS ";
        out += std::to_string(j.channels.size());
        for (BvhChannel c : j.channels) {
            out += ' ';
            out += bvh_channel_name(c);
        }
        out += '\n';
        path.push_back(i);
    }
    close_to(-1);

    out += "MOTION\nFrames: ";
    out += std::to_string(frames);
    out += "\nFrame Time: ";
    text::append_double(out, b.frame_time);
    out += '\n';
    return out;
}

}  // namespace

std::string format_bvh_header(const Bvh& b, std::size_t frames) {
    check_structure(b);
    return header_text(b, frames, 0);
}

std::string format_bvh(const Bvh& b, BvhFormat format) {
    check_writable(b);
    if (format.decimals < -1 || format.decimals > 17)
        throw Error("BVH: decimals must be -1 (shortest exact) or 0 to 17, not " +
                    std::to_string(format.decimals));
    const std::size_t cc = b.channel_count;
    // Rows dominate; about 10 bytes per value is typical of shortest round-trip text.
    std::string out = header_text(b, b.frames(), b.values.size() * 10);
    if (format.decimals < 0) {
        // Shortest text formatted a block of rows at a time into a small buffer that stays in
        // cache, then appended.
        const std::size_t frames = b.frames();
        const std::size_t block = std::max<std::size_t>(1, 4096 / cc);
        std::vector<char> buffer(block * cc * (text::kMaxShortestChars + 1));
        for (std::size_t f0 = 0; f0 < frames; f0 += block) {
            const std::size_t f1 = std::min(frames, f0 + block);
            char* p = buffer.data();
            for (std::size_t f = f0; f < f1; ++f) {
                const double* row = b.values.data() + f * cc;
                for (std::size_t c = 0; c < cc; ++c) {
                    p = text::write_shortest(p, row[c]);
                    *p++ = c + 1 < cc ? ' ' : '\n';
                }
            }
            out.append(buffer.data(), p);
        }
        return out;
    }
    for (std::size_t f = 0; f < b.frames(); ++f) {
        const double* row = b.values.data() + f * cc;
        for (std::size_t c = 0; c < cc; ++c) {
            if (c) out += ' ';
            text::append_fixed(out, row[c], format.decimals);
        }
        out += '\n';
    }
    return out;
}

void write_bvh(const std::string& path, const Bvh& b, BvhFormat format) {
    write_text_file(path, format_bvh(b, format));
}

}  // namespace av
