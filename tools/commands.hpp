#pragma once
// The subcommands of `tfwarp`. Each one is a thin file: add_<name>_command registers its options
// on the app and returns the function that runs it after parsing succeeded. The run functions
// throw (av::Error, warp::Error, ...) on failure; main prints the message and exits 2.
//
// Every command dispatches on the kind of its input in one place (tools/stream_kind.hpp):
// audio is handled in the command's own file, motion in motion_commands.cpp.
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "film_options.hpp"
#include "verbosity.hpp"

namespace tfwarp {

using RunCommand = std::function<int()>;

struct StretchRequest {
    std::string input, output;
    std::optional<double> factor;        // output duration = factor x input duration
    std::optional<double> duration;      // output seconds (alone, or with timemap)
    std::optional<long long> length;     // output frames
    std::optional<std::string> timemap;  // CSV/JSON time map file
    long long window = 0;                // > 0: fixed window of this many frames
    std::string report;                  // JSON report path, empty = none
    int stream = -1;                     // audio: container stream (--stream N), -1 = best
    // Motion only (motion_commands.cpp):
    std::string root = "travel";  // travel | inplace
    std::string groups;           // joint groups JSON, empty = automatic
    std::string method = "lct";   // lct | resample
    std::string feet = "lock";    // lock | free (planted feet held after the warp)
    bool quiet = false;           // no summary line (a step inside another command)
    unsigned threads = 0;         // --threads; 0 = threads_or_default
    FilmOptions film;             // a film's picture and audio (film_commands.cpp)
};

struct CycleRequest {
    std::string input;
    bool json = false;
    std::optional<double> min_seconds, max_seconds;  // search range; defaults per stream kind
    int stream = -1;                                 // audio: container stream (--stream N), -1 = best
    unsigned threads = 0;                            // --threads; 0 = threads_or_default
};

struct InfoRequest {
    std::string input;
    bool json = false;
    int stream = -1;  // audio: container stream (--stream N), -1 = best
};

RunCommand add_stretch_command(CLI::App& app);
RunCommand add_cycle_command(CLI::App& app);
RunCommand add_info_command(CLI::App& app);
RunCommand add_batch_command(CLI::App& app);
RunCommand add_preview_command(CLI::App& app);
RunCommand add_plot_command(CLI::App& app);

}  // namespace tfwarp
