#pragma once
// Whole text files in and out, for every text format in av (CSV, JSON, BVH, reports).
#include <string>

namespace av {

// The file's bytes; throws av::Error "<path>: no such file" and the like.
std::string read_text_file(const std::string& path);

// Writes `text` to `path` atomically (temporary file beside it, renamed); throws av::Error.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace av
