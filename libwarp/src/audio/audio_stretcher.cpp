#include "warp/audio_stretcher.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <future>
#include <mutex>
#include <optional>
#include <utility>

#include "core/warp.hpp"
#include "warp/error.hpp"
#include "warp/planner.hpp"
#include "warp/thread_pool.hpp"

namespace warp {

OutputClock OutputClock::from_map(const TimeMap& map, double rate, std::size_t input_frames,
                                  std::size_t output_frames) {
    OutputClock c;
    const double in_scale = map.input_seconds() * rate / static_cast<double>(input_frames);
    const double out_scale = static_cast<double>(output_frames) / (map.output_seconds() * rate);
    c.exact_ = [map, rate, in_scale, out_scale](double s) {
        return map.output_of_input(s * in_scale / rate) * rate * out_scale;
    };
    for (const TimePoint& p : map.points()) c.corners_.push_back(p.input_seconds * rate / in_scale);
    return c;
}

OutputClock OutputClock::from_factor(double factor) {
    if (!(factor > 0) || !std::isfinite(factor)) throw Error("the stretch factor must be a positive number");
    OutputClock c;
    c.exact_ = [factor](double s) { return factor * s; };
    return c;
}

long long OutputClock::output_frame(long long input_frame) const {
    return std::llround(exact_(static_cast<double>(input_frame)));
}

TimeMap OutputClock::local_map(long long s0, long long s1, double rate) const {
    const long long o0 = output_frame(s0);
    std::vector<TimePoint> pts;
    for (double corner : corners_)
        if (corner > static_cast<double>(s0) + 0.5 && corner < static_cast<double>(s1) - 0.5)
            pts.push_back({(corner - static_cast<double>(s0)) / rate,
                           (exact_(corner) - static_cast<double>(o0)) / rate});
    const double in_s = static_cast<double>(s1 - s0) / rate;
    const double out_s = static_cast<double>(output_frame(s1) - o0) / rate;
    // Corners that rounding pushed against the ends are dropped: the map stays increasing.
    std::vector<TimePoint> kept;
    for (const TimePoint& p : pts) {
        const double last_out = kept.empty() ? 0.0 : kept.back().output_seconds;
        if (p.output_seconds > last_out && p.output_seconds < out_s) kept.push_back(p);
    }
    kept.push_back({in_s, out_s});
    return TimeMap::from_points(std::move(kept), in_s, out_s);
}

// One section's work: what it needs in, what it gives back. A section depends on nothing
// else, so it can be warped on any thread.
struct AudioStretcher::Section {
    Track input;
    std::optional<TimeMap> map;  // the section's share of the clock, in its own seconds
    std::size_t out_frames = 0;
    long long s1 = 0, o1 = 0;  // where the section ends in the input and in the output
    Track warped;
    std::size_t input_windows = 0, output_windows = 0, jumps = 0;
    double analyse_ms = 0.0, plan_ms = 0.0, warp_ms = 0.0;
    std::exception_ptr error;
    std::future<void> finished;  // valid while a worker warps the section

    bool done() const {
        return !finished.valid() || finished.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
    }
    void wait() const {
        if (finished.valid()) finished.wait();
    }

    // bells: the calling thread's tables, kept across its sections.
    void run(const AudioAnalysisParams& params, BellCache& bells) {
        try {
            if (out_frames == 0) return;
            using clock = std::chrono::steady_clock;
            const auto ms = [](clock::time_point a, clock::time_point b) {
                return std::chrono::duration<double, std::milli>(b - a).count();
            };
            const auto t0 = clock::now();
            const AudioAnalysis a = analyse_audio(input, params);
            const auto t1 = clock::now();
            const Plan plan = plan_warp(a.partition, a.cost, *map, input.rate, out_frames, a.planner);
            const auto t2 = clock::now();
            warped = apply_plan(input, plan, bells);
            const auto t3 = clock::now();
            analyse_ms = ms(t0, t1);
            plan_ms = ms(t1, t2);
            warp_ms = ms(t2, t3);
            input_windows = a.partition.window_count();
            output_windows = plan.windows.size();
            jumps = plan.jump_count();
        } catch (...) {
            error = std::current_exception();
        }
        input = Track{};  // the input copy is not needed once warped
    }
};

// Worker threads taking the sections handed to them, each with its own fold tables; the
// caller's thread warps the others. The pool goes first, so no worker outlives its tables.
struct AudioStretcher::Workers {
    std::vector<BellCache> bells;
    ThreadPool pool;

    explicit Workers(unsigned count) : bells(count), pool(count) {}
};

AudioStretcher::AudioStretcher(std::size_t channels, double rate, OutputClock clock,
                               AudioAnalysisParams analysis, SectionParams sections)
    : channels_(channels),
      rate_(rate),
      clock_(std::move(clock)),
      analysis_(analysis),
      threads_(std::max(1u, sections.threads)) {
    if (channels == 0) throw Error("the input has no channels");
    if (!(rate > 0)) throw Error("the rate must be positive");
    std::size_t s = static_cast<std::size_t>(std::max(1.0, std::round(sections.section_seconds * rate)));
    // Fixed windows keep their grid across sections.
    if (analysis_.fixed_window > 0)
        s = std::max<std::size_t>(1, (s + analysis_.fixed_window / 2) / analysis_.fixed_window) *
            analysis_.fixed_window;
    section_frames_ = s;
}

// The workers are stopped (and joined) before the sections they may still be reading go.
AudioStretcher::~AudioStretcher() { workers_.reset(); }

void AudioStretcher::push(const float* const* planar, std::size_t frames) {
    if (finished_) throw Error("push after finish");
    for (std::size_t done = 0; done < frames;) {
        if (chunks_.empty() || chunks_.back()[0].size() == section_frames_) {
            chunks_.emplace_back(channels_);
            for (auto& ch : chunks_.back()) ch.reserve(section_frames_);
        }
        auto& chunk = chunks_.back();
        const std::size_t take = std::min(frames - done, section_frames_ - chunk[0].size());
        for (std::size_t c = 0; c < channels_; ++c)
            chunk[c].insert(chunk[c].end(), planar[c] + done, planar[c] + done + take);
        done += take;
        buffered_ += take;
    }
    stats_.peak_buffered_frames = std::max(stats_.peak_buffered_frames, buffered());
    // A section is warped once a section and a half is buffered behind it, so the last
    // section's merge rule can be decided without knowing the input's length.
    while (buffered() >= section_frames_ + section_frames_ / 2) warp_section(section_frames_);
}

void AudioStretcher::finish() {
    if (finished_) return;
    finished_ = true;
    if (buffered() > 0) warp_section(buffered());
    collect_ready(true);
}

std::unique_ptr<AudioStretcher::Section> AudioStretcher::cut_section(
    std::vector<std::vector<float>> channels) {
    const std::size_t frames = channels.empty() ? 0 : channels[0].size();
    const long long s0 = consumed_, s1 = consumed_ + static_cast<long long>(frames);
    const long long o0 = clock_.output_frame(s0), o1 = clock_.output_frame(s1);
    if (o1 < o0) throw Error("the time map goes backwards");
    auto section = std::make_unique<Section>();
    section->out_frames = static_cast<std::size_t>(o1 - o0);
    section->s1 = s1;
    section->o1 = o1;
    section->input.rate = rate_;
    section->input.channels = std::move(channels);
    if (section->out_frames > 0) section->map = clock_.local_map(s0, s1, rate_);
    consumed_ = s1;
    return section;
}

void AudioStretcher::warp_section(std::size_t frames) {
    // A whole section is the first chunk, as pushed; the last section (finish) takes every chunk.
    std::vector<std::vector<float>> channels;
    if (frames == chunks_.front()[0].size()) {
        channels = std::move(chunks_.front());
        chunks_.pop_front();
    } else {
        channels.resize(channels_);
        for (std::size_t c = 0; c < channels_; ++c) channels[c].reserve(frames);
        for (auto& chunk : chunks_)
            for (std::size_t c = 0; c < channels_; ++c)
                channels[c].insert(channels[c].end(), chunk[c].begin(), chunk[c].end());
        chunks_.clear();
        if (channels[0].size() != frames) throw Error("internal error: a section is not the input left");
    }
    buffered_ -= frames;
    std::unique_ptr<Section> section = cut_section(std::move(channels));
    if (threads_ > 1 && !workers_) workers_ = std::make_unique<Workers>(threads_ - 1);
    if (!workers_) {
        section->run(analysis_, bells_);
        collect(*section);
        return;
    }
    // Bounded: at most `threads` sections between their cut and their hand-over, so at most
    // that many sections' buffers are alive at once.
    while (in_flight_.size() >= threads_) {
        in_flight_.front()->wait();
        collect_ready(false);
    }
    // To a worker that waits for one; with every worker busy, the caller warps it itself.
    Section* mine = section.get();
    in_flight_.push_back(std::move(section));
    Workers& workers = *workers_;
    const AudioAnalysisParams& params = analysis_;
    const auto warp_there = [mine, &workers, &params](unsigned w) { mine->run(params, workers.bells[w]); };
    if (workers.pool.submit_if_idle(warp_there, mine->finished)) return;
    mine->run(analysis_, bells_);
    collect_ready(false);
}

void AudioStretcher::collect(Section& s) {
    if (s.error) std::rethrow_exception(s.error);
    if (s.out_frames > 0) ready_.push_back(std::move(s.warped.channels));
    count(s);
}

void AudioStretcher::count(const Section& s) {
    if (s.out_frames > 0) {
        stats_.analyse_ms += s.analyse_ms;
        stats_.plan_ms += s.plan_ms;
        stats_.warp_ms += s.warp_ms;
        stats_.input_windows += s.input_windows;
        stats_.output_windows += s.output_windows;
        stats_.jumps += s.jumps;
    }
    ++stats_.sections;
    produced_ = s.o1;
}

void AudioStretcher::collect_ready(bool wait_all) {
    while (!in_flight_.empty()) {
        if (wait_all)
            in_flight_.front()->wait();
        else if (!in_flight_.front()->done())
            return;
        std::unique_ptr<Section> s = std::move(in_flight_.front());
        in_flight_.pop_front();
        collect(*s);
    }
}

std::size_t AudioStretcher::pull_section(std::vector<std::vector<float>>& out) {
    if (workers_) collect_ready(false);
    out.resize(channels_);
    if (ready_.empty()) return 0;
    std::vector<std::vector<float>>& block = ready_.front();
    const std::size_t n = block[0].size();
    for (std::size_t c = 0; c < channels_; ++c) {
        if (out[c].empty())
            out[c].swap(block[c]);  // hand the block over without copying it
        else
            out[c].insert(out[c].end(), block[c].begin(), block[c].end());
    }
    ready_.pop_front();
    return n;
}

std::size_t AudioStretcher::pull(std::vector<std::vector<float>>& out) {
    std::size_t n = 0;
    while (const std::size_t got = pull_section(out)) n += got;
    return n;
}

namespace {

// AudioStretcher::run's reads: one thread at a time (under `mutex`), in section order. A
// section is cut off once a section and a half is read behind its start, as push does: the
// half read past it (`ahead_`) starts the next section, read straight into its buffers.
class SectionReads {
public:
    SectionReads(AudioSource& source, std::size_t channels, std::size_t section_frames)
        : source_(source), channels_(channels), frames_(section_frames), ahead_(channels) {}

    std::mutex mutex;

    // The next section's input into `in` and its number into `index`, the frames now held
    // (its own and the half read past it) into `held`; false when the input has ended.
    bool next(std::vector<std::vector<float>>& in, std::size_t& index, std::size_t& held) {
        if (input_ended_ && ahead_[0].empty()) return false;
        index = next_++;
        in.assign(channels_, {});
        in.swap(ahead_);
        for (auto& ch : in) ch.reserve(frames_);
        fill(in, frames_);
        if (!input_ended_) {
            const std::size_t half = frames_ / 2;
            for (auto& ch : ahead_) ch.reserve(frames_);
            fill(ahead_, half);
            if (ahead_[0].size() < half) {  // the input ends within half a section: the last one
                for (std::size_t c = 0; c < channels_; ++c) {
                    in[c].insert(in[c].end(), ahead_[c].begin(), ahead_[c].end());
                    ahead_[c].clear();
                }
            }
        }
        held = in[0].size() + ahead_[0].size();
        return true;
    }

private:
    // Reads into `into` until it holds `want` frames or the input ends.
    void fill(std::vector<std::vector<float>>& into, std::size_t want) {
        std::size_t held = into[0].size();
        std::vector<float*> at(channels_);
        while (!input_ended_ && held < want) {
            for (std::size_t c = 0; c < channels_; ++c) {
                into[c].resize(want);
                at[c] = into[c].data() + held;
            }
            const std::size_t n = source_.read(at.data(), want - held);
            if (n == 0) input_ended_ = true;
            held += n;
        }
        for (auto& ch : into) ch.resize(held);
    }

    AudioSource& source_;
    std::size_t channels_, frames_;
    std::vector<std::vector<float>> ahead_;
    bool input_ended_ = false;
    std::size_t next_ = 0;
};

// AudioStretcher::run's writes: in section order, by the thread that warped the section. The
// first error stops every thread and is kept for the caller.
class OrderedWrites {
public:
    bool failed() const { return failed_; }
    void fail(std::exception_ptr e) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!error_) error_ = e;
            failed_ = true;
        }
        turn_.notify_all();
    }
    // write() once every section before `index` is written; false (nothing run) after an error.
    template <class Write>
    bool in_turn(std::size_t index, const Write& write) {
        std::unique_lock<std::mutex> lock(mutex_);
        turn_.wait(lock, [&] { return failed_ || next_ == index; });
        if (failed_) return false;
        write();
        ++next_;
        lock.unlock();
        turn_.notify_all();
        return true;
    }
    void rethrow() const {
        if (error_) std::rethrow_exception(error_);
    }

private:
    std::mutex mutex_;
    std::condition_variable turn_;
    std::size_t next_ = 0;
    std::exception_ptr error_;  // the first one, under mutex_
    std::atomic<bool> failed_{false};
};

}  // namespace

void AudioStretcher::run(AudioSource& source, AudioSink& sink) {
    if (finished_ || consumed_ != 0 || buffered_ != 0) throw Error("run on a stretcher already in use");
    finished_ = true;
    SectionReads reads(source, channels_, section_frames_);
    OrderedWrites writes;
    const auto work = [&](BellCache& bells) {
        try {
            for (;;) {
                std::unique_ptr<Section> section;
                std::size_t index = 0, held = 0;
                {
                    std::lock_guard<std::mutex> lock(reads.mutex);
                    std::vector<std::vector<float>> in;
                    if (writes.failed() || !reads.next(in, index, held)) return;
                    stats_.peak_buffered_frames = std::max(stats_.peak_buffered_frames, held);
                    if (in[0].empty()) return;
                    section = cut_section(std::move(in));
                }
                section->run(analysis_, bells);
                const bool written = writes.in_turn(index, [&] {
                    if (section->error) std::rethrow_exception(section->error);
                    count(*section);
                    if (section->out_frames > 0) sink.write(section->warped.channels, section->out_frames);
                });
                if (!written) return;
            }
        } catch (...) {
            writes.fail(std::current_exception());
        }
    };
    ThreadPool helpers(threads_ - 1);
    std::vector<std::future<void>> helped;
    for (unsigned t = 0; t < helpers.size(); ++t)
        helped.push_back(helpers.submit([&](unsigned) {
            BellCache bells;
            work(bells);
        }));
    work(bells_);
    for (std::future<void>& f : helped) f.wait();
    writes.rethrow();
}

Track stretch_audio(const Track& input, const OutputClock& clock, const AudioAnalysisParams& analysis,
                    const SectionParams& sections, StretchStats* stats) {
    AudioStretcher stretcher(input.channel_count(), input.rate, clock, analysis, sections);
    std::vector<const float*> planar;
    for (const auto& ch : input.channels) planar.push_back(ch.data());
    stretcher.push(planar.data(), input.frames());
    stretcher.finish();
    Track out;
    out.rate = input.rate;
    stretcher.pull(out.channels);
    if (stats) *stats = stretcher.stats();
    return out;
}

}  // namespace warp
