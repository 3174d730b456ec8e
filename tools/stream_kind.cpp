#include "stream_kind.hpp"

#include <cctype>

namespace tfwarp {

StreamKind stream_kind_of_path(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return StreamKind::Audio;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return (ext == "bvh" || ext == "csv") ? StreamKind::Motion : StreamKind::Audio;
}

}  // namespace tfwarp
