#pragma once
// What `tfwarp plot` draws from one stream: its samples reduced to what is plotted (the mono
// mix of audio, the curves of motion), and the windows `stretch` would warp it with.
#include <cstddef>
#include <string>
#include <vector>

#include "av/motion_clip.hpp"
#include "plot_audio.hpp"
#include "warp/joint_groups.hpp"
#include "warp/motion_curves.hpp"
#include "warp/motion_warp.hpp"
#include "warp/partition.hpp"
#include "warp/planner.hpp"

namespace tfwarp {

// Audio is analysed in its first kMaxPlotFrames frames at most: the analysis grows with what is
// held, and a longer file would need gigabytes. The waveform and the LCT image are reduced from
// every frame as it is read (plot_audio.hpp).
constexpr std::size_t kMaxPlotFrames = std::size_t{1} << 22;

struct PlotStream {
    bool motion = false;
    double rate = 0;
    std::vector<float> mono;       // audio: the mix (of the excerpt analysed)
    std::size_t total_frames = 0;  // audio: every frame of the file, mono.size() unless excerpted
    PlotAudio reduced;             // audio: the envelope and the LCT image, when asked for
    av::MotionClip stream;         // motion
    warp::MotionCurves curves;
    std::vector<warp::ChannelGroup> groups;

    std::size_t frames() const { return motion ? curves.track.frames() : mono.size(); }
    double seconds() const { return frames() / rate; }
    // The whole stream, of which seconds() may be the excerpt analysed.
    double total_seconds() const { return motion ? seconds() : total_frames / rate; }
    bool excerpted() const { return !motion && total_frames > mono.size(); }
};

// Audio (stream N of a container, -1: the file's audio; its first max_frames frames, the whole
// file reduced as `reduce` asks when given) or motion, by the path's kind. Throws av::Error
// "<path>: ..." for a file too short to plot.
PlotStream load_plot_stream(const std::string& path, int stream, std::size_t max_frames = kMaxPlotFrames,
                            const PlotReductionFor& reduce = {});

// Partition, costs and planner settings as `stretch` computes them.
struct PlotWindows {
    warp::Partition partition;
    std::vector<double> cost;
    warp::PlannerParams planner;
    warp::MotionAnalysis motion;
};

// The motion planner's settings as `stretch` sets them, so the plotted plan is the one it
// makes (a one-cycle clip is continued at its ends, rates as they are: that needs the rate
// flags). window > 0: fixed windows of that many frames.
warp::MotionPlanParams plot_motion_params(long long window, const warp::MotionCurveLayout& layout);

PlotWindows analyse_plot_stream(const PlotStream& s, long long window);

// The curves worth looking at: the three most varied of the driving group (or of all).
std::vector<std::size_t> chosen_curves(const PlotStream& s, const PlotWindows& w);

// A curve's legend: joint and component, or the CSV column's name.
std::string curve_name(const PlotStream& s, std::size_t curve);

// The channels of the group the cycle is found from, and its name.
const std::vector<std::size_t>& driving_channels(const PlotStream& s, const PlotWindows& w);
const std::string& driving_group_name(const PlotStream& s, const PlotWindows& w);

// Rotation vectors (radians) are plotted in degrees.
constexpr double kDegrees = 180.0 / 3.14159265358979323846;

}  // namespace tfwarp
