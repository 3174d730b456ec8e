#pragma once
// The audio stretch as the tools run it: the input is cut into independent sections of a few
// seconds, each analysed, planned and warped on its own and pinned to where the map sends its
// ends. Memory is bounded by a section and a half of input whatever the file's length, and the
// result depends only on the input and the settings, not on how the input arrives: the
// whole-file call and block-by-block streaming give the same samples.
//
// Sections are cut every `section_seconds` of input (a multiple of the fixed window when one is
// forced); the last section takes the remainder, merged with the one before it when shorter than
// half a section. Each section's first and last windows are protected by the planner, so no
// jump ever folds across a section boundary.
//
// Because sections are independent, they may be warped on worker threads (SectionParams::threads):
// the output is handed over in section order and is the same, sample for sample, for any count.
// Two ways to feed it: push / finish / pull (the caller's thread reads and writes, workers warp),
// or run with a source and a sink (each thread reads, warps and writes whole sections in turn).
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "warp/audio_analysis.hpp"
#include "warp/audio_source.hpp"
#include "warp/bell.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace warp {

// Where each input frame goes in the output: a monotone map of frames, o(0) = 0.
class OutputClock {
public:
    // The map scaled so that the input's end (input_frames) lands exactly on output_frames.
    static OutputClock from_map(const TimeMap& map, double rate, std::size_t input_frames,
                                std::size_t output_frames);
    // o(s) = round(factor * s): needs no input length (streams of unknown length).
    static OutputClock from_factor(double factor);

    long long output_frame(long long input_frame) const;
    // The map of the input section [s0, s1) in the section's own seconds.
    TimeMap local_map(long long s0, long long s1, double rate) const;

private:
    std::function<double(double)> exact_;  // input frame -> fractional output frame
    std::vector<double> corners_;          // input frames where the map changes slope
};

struct SectionParams {
    double section_seconds = 6.0;
    // Sections warped at once on this many threads: the caller's (in push and finish, or run)
    // and threads - 1 more; 0 or 1 = the caller's only. At most `threads` sections are in
    // flight, so memory stays bounded whatever the stream's length.
    unsigned threads = 1;
};

struct StretchStats {
    std::size_t sections = 0;
    std::size_t input_windows = 0;
    std::size_t output_windows = 0;
    std::size_t jumps = 0;
    double analyse_ms = 0.0, plan_ms = 0.0, warp_ms = 0.0;  // time spent in each phase
    std::size_t peak_buffered_frames = 0;                   // most input frames held at once (memory bound)
};

class AudioStretcher {
public:
    AudioStretcher(std::size_t channels, double rate, OutputClock clock, AudioAnalysisParams analysis = {},
                   SectionParams sections = {});
    ~AudioStretcher();
    AudioStretcher(const AudioStretcher&) = delete;
    AudioStretcher& operator=(const AudioStretcher&) = delete;

    // Appends `frames` frames: planar[c] points at channel c's samples.
    void push(const float* const* planar, std::size_t frames);
    // No more input: the last section is warped (and, with threads, every section is waited for).
    void finish();
    // Moves every output frame ready so far to the end of out[c] (out is resized to the
    // channel count). Returns the number of frames moved. With threads, a section still being
    // warped by a worker is not waited for: its output comes with a later pull.
    std::size_t pull(std::vector<std::vector<float>>& out);
    // The same for the oldest ready section only (0: none ready): each section's buffers are
    // handed over as the warp made them, never appended to another's (with threads two
    // sections are often ready at once, and joining them copied half the output).
    std::size_t pull_section(std::vector<std::vector<float>>& out);
    // The whole stream instead of push / finish / pull: read from `source` to its end, each
    // section's output handed to `sink` in order, the same sections and samples. With threads
    // the thread that warps a section also reads its input and writes its output (the reads,
    // and the writes, one after another in section order), so a section's samples stay on the
    // core that uses them instead of crossing to a worker and back. Only on a stretcher that
    // nothing was pushed to; errors of source, warp or sink come out of run after every thread
    // has stopped.
    void run(AudioSource& source, AudioSink& sink);

    const StretchStats& stats() const { return stats_; }
    long long input_frames() const { return consumed_ + static_cast<long long>(buffered()); }
    long long output_frames() const { return produced_; }

private:
    struct Section;
    struct Workers;
    std::size_t buffered() const { return buffered_; }
    void warp_section(std::size_t frames);
    // A section of these input channels, cut at consumed_ (which moves past it).
    std::unique_ptr<Section> cut_section(std::vector<std::vector<float>> channels);
    void count(const Section& done);    // adds a finished section's stats
    void collect(Section& done);        // queues a finished section's output, adds its stats
    void collect_ready(bool wait_all);  // collects finished sections in order

    std::size_t channels_;
    double rate_;
    OutputClock clock_;
    AudioAnalysisParams analysis_;
    std::size_t section_frames_;
    // The input not yet warped, in chunks of one section each (the last one filling): a
    // section is handed to its warp as it was pushed, without a copy.
    std::deque<std::vector<std::vector<float>>> chunks_;
    std::size_t buffered_ = 0;                           // frames in chunks_
    std::deque<std::vector<std::vector<float>>> ready_;  // finished sections' output, in order
    long long consumed_ = 0;                             // input frames already warped
    long long produced_ = 0;                             // output frames produced so far
    bool finished_ = false;
    StretchStats stats_;
    unsigned threads_ = 1;
    std::deque<std::unique_ptr<Section>> in_flight_;  // in section order
    std::unique_ptr<Workers> workers_;
    BellCache bells_;  // the caller's thread's fold tables, kept across sections
};

// The whole track through the same sections.
Track stretch_audio(const Track& input, const OutputClock& clock, const AudioAnalysisParams& analysis = {},
                    const SectionParams& sections = {}, StretchStats* stats = nullptr);

}  // namespace warp
