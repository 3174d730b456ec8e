#include "media/output_container.hpp"

#include "av/path_extension.hpp"

namespace av::ff {
namespace {

// The temporary's name does not end in the target's extension, so the muxer is named.
const char* muxer_for(const std::string& path) {
    const std::string ext = lowercase_extension(path);
    if (ext == "mp4" || ext == "m4v") return "mp4";
    if (ext == "mov") return "mov";
    if (ext == "mkv") return "matroska";
    throw Error(path + ": a film is written as .mp4, .m4v, .mov or .mkv, not '." + ext + "'");
}

}  // namespace

OutputContainer::OutputContainer(const std::string& path) : path_(path) {
    const char* muxer = muxer_for(path);
    mp4_family_ = std::string(muxer) != "matroska";
    temp_ = std::make_unique<AtomicFile>(path);
    AVFormatContext* raw = nullptr;
    check(avformat_alloc_output_context2(&raw, nullptr, muxer, temp_->temp_path().c_str()), path,
          "cannot set up the muxer");
    fmt_.reset(raw);
}

AVStream* OutputContainer::add_stream() {
    AVStream* st = avformat_new_stream(fmt_.get(), nullptr);
    if (!st) throw Error(path_ + ": out of memory adding a stream");
    return st;
}

void OutputContainer::write_header() {
    check(avio_open(&fmt_->pb, temp_->temp_path().c_str(), AVIO_FLAG_WRITE), path_,
          "cannot write " + temp_->temp_path());
    AVDictionary* opts = nullptr;
    if (mp4_family_) av_dict_set(&opts, "movflags", "+faststart", 0);
    int r = avformat_write_header(fmt_.get(), &opts);
    av_dict_free(&opts);
    check(r, path_, "cannot write the header");
}

void OutputContainer::write(AVPacket* pkt) {
    check(av_interleaved_write_frame(fmt_.get(), pkt), path_, "write failed");
}

void OutputContainer::finish() {
    check(av_write_trailer(fmt_.get()), path_, "cannot finish the file");
    check(avio_closep(&fmt_->pb), path_, "cannot close " + temp_->temp_path());
    temp_->commit();
}

}  // namespace av::ff
