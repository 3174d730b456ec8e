#pragma once
// Opening a media file for reading, as every FFmpeg reader in av/ does it. Internal to av/.
#include <string>

#include "media/ffmpeg_handles.hpp"

namespace av::ff {

// The file opened and its stream information read; throws av::Error "<path>: ...".
InputFormat open_media_input(const std::string& path);

}  // namespace av::ff
