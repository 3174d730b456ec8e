#pragma once
// Spectral feature frames of a Track for alignment (design §7): log-mel band energies or MFCCs
// every `hop_seconds`, computed at the stream's own rate (mel bands are placed in Hz, so two
// files at different rates give comparable frames without resampling).
//
// Frame k is centred at k * hop where hop = duration / (frames - 1) is the nominal hop
// adjusted so that the first frame sits at 0 s and the last exactly at the end: two feature
// sequences then map onto their streams' time axes without an end remainder.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "warp/track.hpp"

namespace warp {

enum class FeatureKind { LogMel, Mfcc };

// The deepest floor of the levels (dB under the loudest band of the take).
constexpr double kFeatureFloorDb = 80.0;

struct FeatureParams {
    FeatureKind kind = FeatureKind::LogMel;  // measured: smaller worst-case error than MFCC
    double hop_seconds = 0.010;              // nominal hop
    double window_seconds = 0.025;           // Hann window, centred on the frame time
    std::size_t mel_bands = 40;
    double min_hz = 60.0;
    double max_hz = 7000.0;       // clamped to 0.45 x rate (16 kHz files keep all bands)
    std::size_t mfcc_count = 13;  // MFCC: coefficients 1 .. mfcc_count-1 (c0, loudness, dropped)
    bool normalise = true;        // subtract each dimension's mean and divide by its deviation
                                  // over the file: removes a fixed EQ / channel difference
    // Each dimension's slope over +-2 frames (after normalising), times this, appended as
    // further dimensions (0: none). Two voices shape the spectrum differently but change it at
    // the same moments (a word's start, a vowel's turn), so the slopes match across voices
    // where the levels do not. Measured: the alignment's word onsets closer across voices.
    double delta_weight = 1.0;
    double floor_db = kFeatureFloorDb;  // levels under (loudest band - floor_db) are one level
};

struct FeatureFrames {
    double hop_seconds = 0.0;      // exact spacing of frame centres
    std::size_t dims = 0;          // the bands or coefficients, twice that with slopes
    std::vector<float> values;     // frames() x dims, row-major
    std::vector<float> energy_db;  // per frame: mean mel-band power in dB (before normalising)

    std::size_t frames() const { return dims ? values.size() / dims : 0; }
    const float* frame(std::size_t k) const { return values.data() + k * dims; }
};

// Channels are mixed to mono first. Empty track (or rate <= 0): empty result.
FeatureFrames compute_features(const Track& track, const FeatureParams& params = {});

// The same frames computed block by block, from a stream whose length is known in advance (the
// frame times depend on it): only about a window of samples is held, so a long file need not
// be in memory; the frames themselves (80 numbers every 10 ms: 40 bands, 40 slopes) are. compute_features is
// this run over the whole track.
class FeatureStream {
public:
    FeatureStream(std::size_t channels, std::size_t frames, double rate, const FeatureParams& params = {});
    ~FeatureStream();
    FeatureStream(const FeatureStream&) = delete;
    FeatureStream& operator=(const FeatureStream&) = delete;
    // The next `frames` frames of each channel (planar[c]); at most the length given.
    void push(const float* const* planar, std::size_t frames);
    // After the last push: how far (dB) the take's quiet frames (its quietest tenth, mean band
    // power) lie under its loudest band, at most kFeatureFloorDb.
    double quiet_depth_db();
    // After the last push (the samples never pushed count as silence); the second with another
    // floor than the parameters'.
    FeatureFrames finish();
    FeatureFrames finish(double floor_db);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The floor two takes to be aligned share, from their quiet depths: the noisier take's quiet
// tenth, never shallower than kMinSharedFloorDb. What lies under one take's noise (a word's
// fading tail, a weak lead-in) cannot be matched in the other; kept in the clean take only, it
// pulls the path off the words' true ends and starts. Measured: map error against the true map
// and word onsets closer on noisy dubs.
constexpr double kMinSharedFloorDb = 20.0;
double shared_floor_db(double guide_depth_db, double dub_depth_db);

struct TakeFeatures {
    FeatureFrames guide, dub;
};
// Both takes, after their last push, finished at their shared floor (one after the other, so
// that each frees its band powers before the next is finished).
TakeFeatures finish_at_shared_floor(FeatureStream& guide, FeatureStream& dub);

// Below this peak (-80 dBFS) an input counts as silent: nothing aligns, beat-tracks or warps it.
constexpr float kSilentPeak = 1e-4f;

// Throws warp::Error "the <role> is silent (peak below -80 dBFS)" when `peak` is below kSilentPeak.
void refuse_silence(float peak, const std::string& role);

}  // namespace warp
