#pragma once
// A file name's extension, as every format decision in av and tools reads it.
#include <cctype>
#include <string>

namespace av {

// "Walk.BVH" -> "bvh"; "" when the last path component has no dot.
inline std::string lowercase_extension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace av
