#pragma once
// "Did you mean ...?" for a mistyped subcommand or option. CLI11 only says that an argument
// was not expected; this finds the nearest name the command line does accept.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace tfwarp {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// neighbours each cost 1 ("strech" -> "stretch" is 1, "facotr" -> "factor" is 1).
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `word`, when it is near enough to be what was meant: at most a
// third of the word's letters away (at least 1, at most 3). Ties go to the first candidate.
std::optional<std::string> nearest_name(const std::string& word, const std::vector<std::string>& candidates);

// For a command line that failed to parse (`args` without the program name): a hint naming
// the nearest subcommand or option and the command's usage, or "" when no name is near.
std::string parse_error_hint(const CLI::App& app, const std::vector<std::string>& args);

// "no command given; the commands are: stretch, loop, ..." for a bare `tfwarp`.
std::string command_list(const CLI::App& app);

// The "Usage:" line of a (sub)command's help without that word ("" if none); `parents` is
// the command line before its name ("tfwarp").
std::string usage_line(const CLI::App& command, const std::string& parents = "");

}  // namespace tfwarp
