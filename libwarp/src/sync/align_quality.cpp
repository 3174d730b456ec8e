#include "warp/align_quality.hpp"

namespace warp {
namespace {

constexpr double kSegmentMinConfidence = 0.5;
constexpr double kSegmentMaxResidualMs = 45.0;  // ITU-R BT.1359: early sound detectable beyond
constexpr double kMinSpeechFraction = 0.2;
// A word entered this steeply from a pause, in a segment that matches only fairly, is as often
// off by more than the limit as a weak segment is. Measured in bench/align_random.py: up to a
// confidence of 0.9 the words this flags are off as often as those under 0.8 (0.95 adds words
// that are not).
constexpr double kSteepEntryRate = 2.2;
constexpr double kSteepEntryMaxConfidence = 0.9;

}  // namespace

const char* poor_segment_reason(const AlignmentSegment& s) {
    if (s.speech_fraction < kMinSpeechFraction) return nullptr;
    if (s.confidence < kSegmentMinConfidence) return "weak match";
    if (s.residual_ms > kSegmentMaxResidualMs) return "the map could not follow the path";
    if (s.entry_rate > kSteepEntryRate && s.confidence < kSteepEntryMaxConfidence)
        return "a word entered steeply from a pause, its onset may be off";
    return nullptr;
}

}  // namespace warp
