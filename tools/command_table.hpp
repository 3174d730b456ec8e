#pragma once
// Every subcommand of tfwarp registered on one CLI11 app: used by main() and, once per job,
// by `batch`, so a job line accepts exactly what the command line does.
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace av {
class FileSet;
}

namespace tfwarp {

using CommandTable = std::map<std::string, RunCommand>;

// Registers every subcommand except `batch` itself on `app`.
CommandTable register_commands(CLI::App& app);

// Parses `args` (without the program name) on a fresh app and runs the chosen subcommand.
// Throws what the command throws; CLI11 parse errors come out as std::runtime_error with
// CLI11's message. Returns the command's exit status. threads > 0: a command that takes
// --threads and was not given it runs with this many (batch: 1 per job). The job's files are
// checked against, and recorded in, `batch_files` (the batch's own set) when given, so that no
// job writes what another reads or writes; its outputs are committed when it succeeds.
int run_command_line(const std::vector<std::string>& args, unsigned threads = 0,
                     av::FileSet* batch_files = nullptr);

}  // namespace tfwarp
