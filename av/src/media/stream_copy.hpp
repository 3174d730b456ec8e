#pragma once
// A stream of an input film added to an output as it is: codec parameters, side data (a
// phone's rotation), language and title, and timing hints, for packets copied without decoding.
#include "media/ffmpeg_handles.hpp"
#include "media/output_container.hpp"

namespace av::ff {

AVStream* add_copied_stream(OutputContainer& out, const AVFormatContext* in, int index);

// The input stream's side data (the display matrix above all) and tags onto `dst`.
void copy_stream_extras(const AVStream* src, AVStream* dst, const std::string& path);

}  // namespace av::ff
