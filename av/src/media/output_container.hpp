#pragma once
// A film being written: the muxer chosen by the output's extension (.mp4/.m4v: MP4, .mov:
// QuickTime, .mkv: Matroska), written to a temporary beside the target and renamed onto it by
// finish(). Without finish() the temporary is removed and the target left as it was.
#include <memory>
#include <string>

#include "av/atomic_file.hpp"
#include "media/ffmpeg_handles.hpp"

namespace av::ff {

class OutputContainer {
public:
    // Throws av::Error "<path>: ..." for an extension that holds no film.
    explicit OutputContainer(const std::string& path);
    OutputContainer(const OutputContainer&) = delete;
    OutputContainer& operator=(const OutputContainer&) = delete;

    const std::string& path() const { return path_; }
    AVFormatContext* get() const { return fmt_.get(); }
    bool wants_global_header() const { return (fmt_->oformat->flags & AVFMT_GLOBALHEADER) != 0; }

    AVStream* add_stream();
    // After every stream is added; MP4 and MOV get their index in front (+faststart).
    void write_header();
    // `pkt`'s timestamps in its stream's time base (the one the header fixed).
    void write(AVPacket* pkt);
    void finish();

private:
    std::string path_;
    // Declared before the format so it is destroyed after it: the muxer's file is closed
    // before the temporary is removed.
    std::unique_ptr<AtomicFile> temp_;
    OutputFormat fmt_;
    bool mp4_family_ = false;
};

}  // namespace av::ff
