#include "film_audio.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "av/media_plugin.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/varispeed.hpp"

namespace tfwarp {

std::vector<FilmAudioStream> film_audio_streams(const std::string& path) {
    std::vector<FilmAudioStream> out;
    for (const av::MediaStream& s : av::media_plugin().probe_media(path).streams)
        if (s.type == "audio") out.push_back({s.index, s.language});
    return out;
}

void place_track(warp::Track& track, double seconds, std::size_t frames) {
    const long long shift = std::llround(seconds * track.rate);
    for (auto& ch : track.channels) {
        if (shift > 0)
            ch.insert(ch.begin(), static_cast<std::size_t>(shift), 0.0f);
        else if (shift < 0)
            ch.erase(ch.begin(),
                     ch.begin() + std::min<std::size_t>(ch.size(), static_cast<std::size_t>(-shift)));
        ch.resize(frames, 0.0f);
    }
}

warp::Track film_audio_on_film_time(const std::string& path, int index, double video_start_seconds) {
    av::DecodedAudio d = av::media_plugin().decode_audio(path, index);
    const double offset = d.start_time - video_start_seconds;
    const auto frames = static_cast<std::size_t>(
        std::max(0LL, static_cast<long long>(d.track.frames()) + std::llround(offset * d.track.rate)));
    place_track(d.track, offset, frames);
    return std::move(d.track);
}

warp::Track read_whole(AudioFileInput& in) {
    warp::Track t;
    t.rate = in.info().rate;
    t.channels.resize(in.info().channels);
    for (auto& ch : t.channels) ch.reserve(in.info().frames);
    in.for_each_block([&](const float* const* planar, std::size_t frames) {
        for (std::size_t c = 0; c < t.channels.size(); ++c)
            t.channels[c].insert(t.channels[c].end(), planar[c], planar[c] + frames);
    });
    return t;
}

warp::Track warp_track(const warp::Track& in, const warp::TimeMap& map, std::size_t frames, unsigned threads,
                       bool varispeed) {
    if (varispeed) return warp::varispeed_track(in, map, frames);
    warp::SectionParams sections;
    sections.threads = threads;
    const warp::OutputClock clock = warp::OutputClock::from_map(map, in.rate, in.frames(), frames);
    warp::AudioStretcher stretcher(in.channel_count(), in.rate, clock, {}, sections);
    // Fed a second at a time and emptied as it goes, the stretcher holds a few sections, not a
    // copy of the whole track and its whole warp. Its sections are taken into `ready` and copied
    // into the output, reserved for the exact length: pulled straight into an empty output, the
    // first section would replace the reservation and the rest regrow it by doubling.
    const auto block = static_cast<std::size_t>(std::max(1.0, in.rate));
    warp::Track out;
    out.rate = in.rate;
    out.channels.resize(in.channel_count());
    for (auto& ch : out.channels) ch.reserve(frames + block);
    std::vector<std::vector<float>> ready;
    const auto take = [&] {
        while (stretcher.pull_section(ready) > 0)
            for (std::size_t c = 0; c < ready.size(); ++c) {
                out.channels[c].insert(out.channels[c].end(), ready[c].begin(), ready[c].end());
                ready[c].clear();
            }
    };
    std::vector<const float*> planar(in.channel_count());
    for (std::size_t at = 0; at < in.frames(); at += block) {
        for (std::size_t c = 0; c < planar.size(); ++c) planar[c] = in.channels[c].data() + at;
        stretcher.push(planar.data(), std::min(block, in.frames() - at));
        take();
    }
    stretcher.finish();
    take();
    for (auto& ch : out.channels) ch.resize(frames, 0.0f);
    return out;
}

}  // namespace tfwarp
