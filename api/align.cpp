#include "tfwarp/align.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "facade.hpp"
#include "warp/align_quality.hpp"
#include "warp/dtw.hpp"
#include "warp/features.hpp"

namespace tfwarp {
namespace {

// The features as the command computes them, block by block from the file; finished once
// both takes' floors are known.
std::unique_ptr<warp::FeatureStream> features_of(const warp::Track& track, const char* role) {
    float peak = 0.0f;
    for (const std::vector<float>& ch : track.channels)
        for (float v : ch) peak = std::max(peak, std::abs(v));
    warp::refuse_silence(peak, role);
    auto features = std::make_unique<warp::FeatureStream>(track.channel_count(), track.frames(), track.rate);
    std::vector<const float*> planar;
    for (const std::vector<float>& ch : track.channels) planar.push_back(ch.data());
    features->push(planar.data(), track.frames());
    return features;
}

}  // namespace

Alignment align(const Audio& guide, const Audio& dub, const AlignOptions& options) {
    return translate_errors([&] {
        const warp::Track g = track_of(guide, "the guide");
        const warp::Track d = track_of(dub, "the dub");
        const auto guide_stream = features_of(g, "guide");
        const auto dub_stream = features_of(d, "dub");
        const warp::TakeFeatures takes = warp::finish_at_shared_floor(*guide_stream, *dub_stream);
        const warp::FeatureFrames &fg = takes.guide, &fd = takes.dub;
        warp::DtwParams dp;
        if (options.max_shift != 0.0) dp.max_shift_seconds = options.max_shift;
        if (options.max_rate != 0.0) dp.max_rate = options.max_rate;
        for (const auto& p : options.protect) dp.protect.push_back({p.first, p.second});
        const warp::Alignment al = warp::align_features(fg, fd, g.seconds(), d.seconds(), dp);
        Alignment out;
        out.map = wrap_map(al.map);
        out.confidence = al.confidence;
        for (const warp::AlignmentSegment& s : al.segments) {
            const char* reason = warp::poor_segment_reason(s);
            out.segments.push_back({s.dub_begin, s.dub_end, s.guide_begin, s.guide_end, s.confidence,
                                    s.speech_fraction, s.offset_ms, s.residual_ms, s.entry_rate,
                                    reason != nullptr, reason ? reason : ""});
        }
        return out;
    });
}

}  // namespace tfwarp
