#include <cmath>
#include <string>

#include "facade.hpp"
#include "tfwarp/audio.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/stretch_limits.hpp"

namespace tfwarp {
StretchTarget StretchTarget::by_factor(double factor) {
    StretchTarget t;
    t.factor = factor;
    return t;
}

StretchTarget StretchTarget::by_duration(double seconds) {
    StretchTarget t;
    t.duration = seconds;
    return t;
}

StretchTarget StretchTarget::by_length(long long frames) {
    StretchTarget t;
    t.length = frames;
    return t;
}

StretchTarget StretchTarget::by_time_map(std::vector<TimePoint> points) {
    StretchTarget t;
    t.time_map = std::move(points);
    return t;
}

warp::Track track_of(const Audio& audio, const char* what) {
    if (!(std::isfinite(audio.rate) && audio.rate > 0))
        throw Error(std::string(what) + ": the rate must be a finite number > 0");
    if (audio.channels.empty() || audio.frames() == 0) throw Error(std::string(what) + " has no samples");
    for (const std::vector<float>& ch : audio.channels)
        if (ch.size() != audio.frames()) throw Error(std::string(what) + ": channels of unequal length");
    warp::Track track;
    track.rate = audio.rate;
    track.channels = audio.channels;
    return track;
}

warp::StretchRequestSpec spec_of(const StretchTarget& target, std::size_t window) {
    warp::StretchRequestSpec s;
    s.factor = target.factor;
    s.duration = target.duration;
    s.length = target.length;
    if (target.time_map) {
        s.time_map = "time_map";
        const std::vector<TimePoint> points = *target.time_map;
        s.read_time_map = [points](const std::string& name, double input_seconds, double output_seconds) {
            std::vector<warp::TimePoint> engine;
            for (const TimePoint& p : points) engine.push_back({p.input_seconds, p.output_seconds});
            try {
                return warp::TimeMap::from_points(std::move(engine), input_seconds, output_seconds);
            } catch (const warp::Error& e) {
                throw warp::Error(name + ": " + e.what());
            }
        };
    }
    s.window = static_cast<long long>(window);
    return s;
}

warp::StretchTarget resolve_audio_target(const StretchTarget& target, std::size_t input_frames, double rate,
                                         std::size_t window) {
    return warp::resolve_audio_request(spec_of(target, window), input_frames, rate);
}

std::size_t stretched_length(std::size_t input_frames, double rate, const StretchTarget& target) {
    return translate_errors(
        [&] { return resolve_audio_target(target, input_frames, rate, 0).output_frames; });
}

std::string quality_warning(std::size_t input_frames, double rate, const StretchTarget& target) {
    return translate_errors([&] {
        const warp::StretchRequestSpec spec = spec_of(target);
        return warp::audio_quality_warning(spec, resolve_audio_target(target, input_frames, rate, 0),
                                           input_frames);
    });
}

Audio stretch(const Audio& input, const StretchTarget& target, const StretchOptions& options) {
    return translate_errors([&] {
        warp::check_stretch_request(spec_of(target, options.window));
        const warp::Track track = track_of(input);
        const warp::StretchTarget resolved =
            resolve_audio_target(target, track.frames(), track.rate, options.window);
        warp::AudioAnalysisParams analysis;
        analysis.fixed_window = options.window;
        warp::SectionParams sections;
        sections.threads = options.threads > 0 ? options.threads : 1;
        const warp::OutputClock clock =
            warp::OutputClock::from_map(resolved.map, track.rate, track.frames(), resolved.output_frames);
        warp::Track out = warp::stretch_audio(track, clock, analysis, sections);
        return Audio{out.rate, std::move(out.channels)};
    });
}

}  // namespace tfwarp
