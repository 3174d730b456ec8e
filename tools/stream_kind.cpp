#include "stream_kind.hpp"

#include "av/path_extension.hpp"

namespace tfwarp {

StreamKind stream_kind_of_path(const std::string& path) {
    const std::string ext = av::lowercase_extension(path);
    return (ext == "bvh" || ext == "csv") ? StreamKind::Motion : StreamKind::Audio;
}

}  // namespace tfwarp
