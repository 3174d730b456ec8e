#include "tfwarp/audio_file.hpp"

#include "av/audio_stream.hpp"
#include "facade.hpp"

namespace tfwarp {

struct AudioFileReader::Impl {
    av::AudioReader reader;
    AudioFileInfo info;
};

AudioFileReader::AudioFileReader(const std::string& path) {
    translate_errors([&] {
        impl_.reset(new Impl{av::AudioReader(path), {}});
        const av::AudioInfo& i = impl_->reader.info();
        impl_->info = {i.frames, i.rate, i.channels, i.format_name, i.format.sndfile_format};
    });
}

AudioFileReader::~AudioFileReader() = default;

const AudioFileInfo& AudioFileReader::info() const { return impl_->info; }

std::size_t AudioFileReader::read(std::vector<std::vector<float>>& block, std::size_t max_frames) {
    return translate_errors([&] { return impl_->reader.read(block, max_frames); });
}

struct AudioFileWriter::Impl {
    av::AudioWriter writer;
};

AudioFileWriter::AudioFileWriter(const std::string& path, std::size_t channels, double rate,
                                 int format_code) {
    translate_errors([&] {
        const av::AudioFormat format = av::audio_format_for_path(path, av::AudioFormat{format_code});
        impl_.reset(new Impl{av::AudioWriter(path, format, channels, rate)});
    });
}

AudioFileWriter::~AudioFileWriter() = default;

void AudioFileWriter::write(const std::vector<std::vector<float>>& block, std::size_t begin,
                            std::size_t frames) {
    translate_errors([&] { impl_->writer.write(block, begin, frames); });
}

std::size_t AudioFileWriter::finish() {
    return translate_errors([&] { return impl_->writer.finish().clipped_samples; });
}

}  // namespace tfwarp
