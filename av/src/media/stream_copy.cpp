#include "media/stream_copy.hpp"

#include <cstring>

namespace av::ff {
namespace {

// The input's codec tag is kept only where the output container knows it for this codec;
// otherwise 0 lets the muxer choose (a container change: MP4's avc1 means nothing to Matroska).
unsigned usable_tag(const AVFormatContext* out, const AVCodecParameters* par) {
    if (par->codec_tag == 0 || !out->oformat->codec_tag) return 0;
    unsigned tag = 0;
    if (!av_codec_get_tag2(out->oformat->codec_tag, par->codec_id, &tag)) return 0;
    return av_codec_get_id(out->oformat->codec_tag, par->codec_tag) == par->codec_id ? par->codec_tag : 0;
}

}  // namespace

void copy_stream_extras(const AVStream* src, AVStream* dst, const std::string& path) {
    for (int i = 0; i < src->nb_side_data; ++i) {
        const AVPacketSideData& sd = src->side_data[i];
        uint8_t* data = av_stream_new_side_data(dst, sd.type, sd.size);
        if (!data) throw Error(path + ": out of memory copying stream side data");
        std::memcpy(data, sd.data, sd.size);
    }
    for (const char* key : {"language", "title", "handler_name"})
        if (const AVDictionaryEntry* e = av_dict_get(src->metadata, key, nullptr, 0))
            av_dict_set(&dst->metadata, key, e->value, 0);
}

AVStream* add_copied_stream(OutputContainer& out, const AVFormatContext* in, int index) {
    const AVStream* src = in->streams[index];
    AVStream* dst = out.add_stream();
    check(avcodec_parameters_copy(dst->codecpar, src->codecpar), out.path(),
          "cannot copy the stream parameters");
    dst->codecpar->codec_tag = usable_tag(out.get(), src->codecpar);
    dst->time_base = src->time_base;  // a hint: the muxer may pick its own
    dst->avg_frame_rate = src->avg_frame_rate;
    dst->r_frame_rate = src->r_frame_rate;
    dst->disposition = src->disposition;
    copy_stream_extras(src, dst, out.path());
    return dst;
}

}  // namespace av::ff
