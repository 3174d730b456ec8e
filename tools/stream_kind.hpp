#pragma once
// Which engine front end a file goes to, decided from its name: the single place where the
// tools tell motion (BVH, CSV parameter tracks) from audio (everything libsndfile reads).
#include <string>

namespace tfwarp {

enum class StreamKind { Audio, Motion };

StreamKind stream_kind_of_path(const std::string& path);
inline bool is_motion_path(const std::string& path) {
    return stream_kind_of_path(path) == StreamKind::Motion;
}

}  // namespace tfwarp
