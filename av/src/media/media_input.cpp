#include "media/media_input.hpp"

namespace av::ff {

InputFormat open_media_input(const std::string& path) {
    AVFormatContext* raw = nullptr;
    int r = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (r < 0) throw Error(path + ": cannot open as a media file: " + error_text(r));
    InputFormat fmt(raw);
    check(avformat_find_stream_info(raw, nullptr), path, "cannot read the stream information");
    return fmt;
}

}  // namespace av::ff
