#pragma once
// Batch job files: one job per line, `command,input,output,options`, where options is the rest
// of a tfwarp command line (split on white space; "double quotes" keep spaces). CSV quoting
// applies to the four fields; '#' starts a comment line; blank lines are skipped; a first line
// whose command field is `command` is a header. An empty output field is left out (for
// `cycle`, `info`).
//
//   command,input,output,options
//   stretch,media/voice.wav,out/voice_2x.wav,--factor 2
//   loop,media/walk.bvh,out/walk_loop.bvh,--cycles 4 --root inplace
//   cycle,media/walk.bvh,,--json
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace av {

struct JobLine {
    std::size_t line = 0;           // 1-based line in the file
    std::vector<std::string> args;  // command, input, [output], options...
};

// Throws av::Error("NAME:LINE: problem") for a line without a command and input, or an
// unterminated quote.
std::vector<JobLine> parse_jobs_csv(std::string_view text, const std::string& name_for_errors);
std::vector<JobLine> read_jobs_csv(const std::string& path);

}  // namespace av
