// tfwarp preview OUT.mp4: a film's picture, the motion's skeleton (optionally beside the
// original) or a CSV track's face, and the waveforms of the audio and a guide take, as a video
// that plays in a browser (H.264 + AAC, +faststart).
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "av/audio_input.hpp"
#include "av/bvh.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/media_plugin.hpp"
#include "av/motion_csv.hpp"
#include "av/path_extension.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "preview_audio.hpp"
#include "stretch_target.hpp"

namespace tfwarp {
namespace {

struct PreviewRequest {
    std::string output, motion, audio, original, video, guide, codec = "libx264";
    PixelSize size{960, 540};
    double fps = 0;
    int stream = -1;
    bool quiet = false;
};

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

av::Bvh read_bvh_motion(const std::string& path, const char* option) {
    if (av::lowercase_extension(path) != "bvh")
        throw av::Error(path + ": " + option + " takes a BVH skeleton");
    return av::read_bvh(path);
}

bool is_csv(const std::string& path) { return av::lowercase_extension(path) == "csv"; }

// A one-line bar that redraws itself; only on a terminal.
class ProgressBar {
public:
    explicit ProgressBar(bool on) : on_(on) {}
    void operator()(int64_t done, int64_t total) {
        if (!on_) return;
        const int percent = static_cast<int>(100 * done / std::max<int64_t>(1, total));
        if (percent == last_ && done != total) return;
        last_ = percent;
        constexpr int kWidth = 30;
        const int filled = kWidth * percent / 100;
        std::fprintf(stderr, "\rpreview [%.*s%*s] %3d%% frame %lld/%lld", filled,
                     "##############################", kWidth - filled, "", percent,
                     static_cast<long long>(done), static_cast<long long>(total));
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

private:
    bool on_;
    int last_ = -1;
};

int run_preview(const PreviewRequest& request) {
    if (request.motion.empty() && request.audio.empty() && request.video.empty())
        throw av::Error("give --motion M.bvh|M.csv, --video FILM, --audio A, or several");
    const std::string ext = av::lowercase_extension(request.output);
    if (ext != "mp4" && ext != "m4v" && ext != "mov")
        throw av::Error(request.output + ": the preview is an MP4 video: name it .mp4");
    // A bad output path fails before the render, not after it.
    av::declare_files({request.motion, request.audio, request.original, request.video, request.guide},
                      {request.output});

    av::PreviewParams params;
    params.path = request.output;
    params.width = request.size.width;
    params.height = request.size.height;
    params.video_codec = request.codec;
    if (request.fps != 0 && request.fps < 1)
        throw av::Error("--fps " + std::to_string(request.fps) + ": in 1 .. 1000 (0: the default)");
    if (request.fps > 0) params.fps = av::media_plugin().rational_frame_rate(request.fps);

    std::optional<av::Bvh> motion, original;
    std::optional<av::CurveTable> curves;
    std::unique_ptr<av::PreviewAudio> audio, guide;
    av::PreviewInput input;
    if (!request.video.empty()) {
        input.film = request.video;
        input.film_label = base_name(request.video);
    }
    if (is_csv(request.motion)) {
        if (!request.original.empty())
            throw av::Error("--side-by-side draws two BVH skeletons, not a CSV track");
        curves = av::read_motion_csv(request.motion);
        input.curves = &*curves;
        input.curves_label = base_name(request.motion);
    } else if (!request.motion.empty()) {
        motion = read_bvh_motion(request.motion, "--motion");
        input.motion = &*motion;
        input.motion_label =
            request.original.empty() ? base_name(request.motion) : "warped: " + base_name(request.motion);
    }
    if (!request.original.empty()) {
        original = read_bvh_motion(request.original, "--side-by-side");
        input.original = &*original;
        input.original_label = "input: " + base_name(request.original);
    }
    if (!request.audio.empty()) {
        audio = open_preview_audio(request.audio, request.stream);
        input.audio = audio.get();
        input.audio_label = base_name(request.audio);
    }
    if (!request.guide.empty()) {
        guide = open_preview_audio(request.guide);
        input.guide = guide.get();
        input.guide_label = "guide: " + base_name(request.guide);
    }

    ProgressBar bar(!request.quiet && isatty(STDERR_FILENO));
    params.progress = [&bar](int64_t done, int64_t total) { bar(done, total); };
    const av::PreviewResult res = av::media_plugin().render_preview(input, params);
    if (!request.quiet)
        std::printf("%s: %dx%d, %lld frames at %s fps (%.3f s), %s%s\n", request.output.c_str(), res.width,
                    res.height, static_cast<long long>(res.video_frames),
                    format_number(static_cast<double>(res.fps.num) / res.fps.den).c_str(), res.seconds,
                    request.codec == "mpeg4" ? "MPEG-4 Part 2" : "H.264", audio ? " + AAC" : "");
    return 0;
}

}  // namespace

RunCommand add_preview_command(CLI::App& app) {
    auto req = std::make_shared<PreviewRequest>();
    auto* cmd = app.add_subcommand(
        "preview", "Render OUT.mp4: a film's picture, a skeleton or a CSV face, and waveforms, in sync");
    cmd->add_option("OUT", req->output, "output video (.mp4: H.264 + AAC, plays in a browser)")->required();
    cmd->add_option("--video", req->video, "film whose picture is drawn (MP4/MOV/MKV, any FFmpeg reads)")
        ->type_name("FILM");
    auto* motion = cmd->add_option("--motion", req->motion,
                                   "motion to draw: a BVH skeleton, or a CSV track (a curve named *mouth* "
                                   "or *jaw* as a face, the others as bars)")
                       ->type_name("M.bvh|M.csv");
    auto* audio =
        cmd->add_option("--audio", req->audio,
                        "audio track heard and drawn: WAV/FLAC/OGG/AIFF or any container FFmpeg reads")
            ->type_name("A");
    cmd->add_option("--guide", req->guide, "guide take drawn under the audio's waveform (not heard)")
        ->needs(audio)
        ->type_name("G");
    cmd->add_option("--stream", req->stream, "audio: stream N of the --audio container")->type_name("N");
    cmd->add_option("--size", req->size, "video size WxH (default 960x540; odd sizes lose a row/column)")
        ->type_name("WxH")
        ->check(pixel_size_in({av::kPreviewMinWidth, av::kPreviewMinHeight},
                              {av::kPreviewMaxWidth, av::kPreviewMaxHeight}));
    cmd->add_option("--fps", req->fps,
                    "frames per second (default: the film's rate, else the motion's, or 30)")
        ->type_name("F")
        ->check(finite_number({0.0, 1000.0, false, "in 1 .. 1000 (0: the default)"}));
    cmd->add_option("--side-by-side", req->original, "draw this original motion beside --motion")
        ->needs(motion)
        ->type_name("ORIG.bvh");
    cmd->add_option("--codec", req->codec,
                    "video encoder: libx264 (H.264) or mpeg4 (fallback; browsers do not play it)")
        ->check(CLI::IsMember({"libx264", "mpeg4"}));
    cmd->add_flag("-q,--quiet", req->quiet, "no progress bar and no summary line");
    return [req]() { return run_preview(*req); };
}

}  // namespace tfwarp
