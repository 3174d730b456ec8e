#include "warp/audio_stretcher.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>
#include <utility>

#include "core/warp.hpp"
#include "warp/error.hpp"
#include "warp/planner.hpp"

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
    bool done = false;  // guarded by Workers::mutex when there are workers

    // bells: the calling thread's tables, kept across its sections.
    void run(const AudioAnalysisParams& params, BellCache& bells) {
        try {
            if (out_frames == 0) return;
            using clock = std::chrono::steady_clock;
            const auto ms = [](clock::time_point a, clock::time_point b) {
                return std::chrono::duration<double, std::milli>(b - a).count();
            };
            const auto t0 = clock::now();
            const Analysis a = analyse_audio(input, params);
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

// Worker threads taking the sections handed to them; the caller's thread warps the others.
struct AudioStretcher::Workers {
    std::mutex mutex;
    std::condition_variable work, finished;
    std::deque<Section*> queue;
    std::size_t idle = 0;  // workers waiting for a section
    bool stop = false;
    std::vector<std::thread> threads;

    Workers(unsigned count, const AudioAnalysisParams& params) {
        for (unsigned i = 0; i < count; ++i) threads.emplace_back([this, &params] { loop(params); });
    }
    ~Workers() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            stop = true;
        }
        work.notify_all();
        for (std::thread& t : threads) t.join();
    }
    void loop(const AudioAnalysisParams& params) {
        BellCache bells;
        for (;;) {
            Section* s = nullptr;
            {
                std::unique_lock<std::mutex> lock(mutex);
                ++idle;
                work.wait(lock, [this] { return stop || !queue.empty(); });
                --idle;
                if (stop) return;
                s = queue.front();
                queue.pop_front();
            }
            s->run(params, bells);
            {
                std::lock_guard<std::mutex> lock(mutex);
                s->done = true;
            }
            finished.notify_all();
        }
    }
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
    if (threads_ > 1 && !workers_) workers_ = std::make_unique<Workers>(threads_ - 1, analysis_);
    if (!workers_) {
        section->run(analysis_, bells_);
        collect(*section);
        return;
    }
    // Bounded: at most `threads` sections between their cut and their hand-over, so at most
    // that many sections' buffers are alive at once.
    while (in_flight_.size() >= threads_) {
        {
            std::unique_lock<std::mutex> lock(workers_->mutex);
            workers_->finished.wait(lock, [this] { return in_flight_.front()->done; });
        }
        collect_ready(false);
    }
    // To a worker that waits for one; with every worker busy, the caller warps it itself.
    Section* mine = section.get();
    bool handed = false;
    {
        std::lock_guard<std::mutex> lock(workers_->mutex);
        if (workers_->idle > workers_->queue.size()) {
            workers_->queue.push_back(mine);
            handed = true;
        }
        in_flight_.push_back(std::move(section));
    }
    if (handed) {
        workers_->work.notify_one();
        return;
    }
    mine->run(analysis_, bells_);
    {
        std::lock_guard<std::mutex> lock(workers_->mutex);
        mine->done = true;
    }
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
        {
            std::unique_lock<std::mutex> lock(workers_->mutex);
            if (wait_all)
                workers_->finished.wait(lock, [this] { return in_flight_.front()->done; });
            else if (!in_flight_.front()->done)
                return;
        }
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

void AudioStretcher::run(AudioSource& source, AudioSink& sink) {
    if (finished_ || consumed_ != 0 || buffered_ != 0) throw Error("run on a stretcher already in use");
    finished_ = true;
    const std::size_t S = section_frames_, half = section_frames_ / 2;
    // The reads: one thread at a time, in section order. A section is cut off once a section
    // and a half is read behind its start, as push does: the half read past it (`ahead`) starts
    // the next section, read straight into that section's buffers.
    std::mutex read_mutex;
    std::vector<std::vector<float>> ahead(channels_);
    bool input_ended = false;
    std::size_t next_read = 0;
    // Reads into `into` until it holds `want` frames or the input ends.
    const auto fill = [&](std::vector<std::vector<float>>& into, std::size_t want) {
        std::size_t held = into[0].size();
        std::vector<float*> at(channels_);
        while (!input_ended && held < want) {
            for (std::size_t c = 0; c < channels_; ++c) {
                into[c].resize(want);
                at[c] = into[c].data() + held;
            }
            const std::size_t n = source.read(at.data(), want - held);
            if (n == 0) input_ended = true;
            held += n;
        }
        for (auto& ch : into) ch.resize(held);
    };
    // The writes: in section order, by the thread that warped the section.
    std::mutex write_mutex;
    std::condition_variable write_turn;
    std::size_t next_write = 0;
    std::exception_ptr error;  // the first one, under write_mutex
    std::atomic<bool> failed{false};
    const auto fail = [&](std::exception_ptr e) {
        {
            std::lock_guard<std::mutex> lock(write_mutex);
            if (!error) error = e;
            failed = true;
        }
        write_turn.notify_all();
    };

    const auto work = [&](BellCache& bells) {
        try {
            for (;;) {
                std::unique_ptr<Section> section;
                std::size_t index = 0;
                {
                    std::lock_guard<std::mutex> lock(read_mutex);
                    if (failed || (input_ended && ahead[0].empty())) return;
                    index = next_read++;
                    std::vector<std::vector<float>> in(channels_);
                    in.swap(ahead);
                    for (auto& ch : in) ch.reserve(S);
                    fill(in, S);
                    if (!input_ended) {
                        for (auto& ch : ahead) ch.reserve(S);
                        fill(ahead, half);
                        if (ahead[0].size() < half) {  // the input ends within half a section: the last one
                            for (std::size_t c = 0; c < channels_; ++c) {
                                in[c].insert(in[c].end(), ahead[c].begin(), ahead[c].end());
                                ahead[c].clear();
                            }
                        }
                    }
                    const std::size_t held = in[0].size() + ahead[0].size();
                    stats_.peak_buffered_frames = std::max(stats_.peak_buffered_frames, held);
                    if (in[0].empty()) return;
                    section = cut_section(std::move(in));
                }
                section->run(analysis_, bells);
                std::unique_lock<std::mutex> lock(write_mutex);
                write_turn.wait(lock, [&] { return failed || next_write == index; });
                if (failed) return;
                if (section->error) std::rethrow_exception(section->error);
                count(*section);
                if (section->out_frames > 0) sink.write(section->warped.channels, section->out_frames);
                ++next_write;
                lock.unlock();
                write_turn.notify_all();
            }
        } catch (...) {
            fail(std::current_exception());
        }
    };
    std::vector<std::thread> helpers;
    try {
        for (unsigned t = 1; t < threads_; ++t)
            helpers.emplace_back([&] {
                BellCache bells;
                work(bells);
            });
    } catch (const std::system_error&) {
        // No thread to spare: the ones started do the work.
    }
    work(bells_);
    for (std::thread& t : helpers) t.join();
    if (error) std::rethrow_exception(error);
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
