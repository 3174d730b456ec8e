#pragma once
// The audio of `tfwarp preview` as the renderer reads it: in passes over the file, so a track
// of any length is never whole in memory. Standard input can be read only once, so it is
// decoded whole, as a container FFmpeg decodes is (AudioFileInput).
#include <memory>
#include <string>

#include "av/preview.hpp"

namespace tfwarp {

// stream as AudioFileInput's. Throws av::Error "<path>: ...".
std::unique_ptr<av::PreviewAudio> open_preview_audio(const std::string& path, int stream = -1);

}  // namespace tfwarp
