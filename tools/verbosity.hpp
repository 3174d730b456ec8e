#pragma once
// -q/--quiet and -v/--verbose, taken by every subcommand. Quiet drops the summary line and the
// progress bar (errors, warnings and what a command was asked to print stay); verbose adds
// what each stage cost. The level belongs to the command running on the calling thread, so
// the jobs of `batch` each keep their own.
#include <cstdio>

#include <CLI/CLI.hpp>

namespace tfwarp {

enum class Verbosity { quiet, normal, verbose };

// Adds -q/--quiet and -v/--verbose to every subcommand of `app` that lacks them.
void add_verbosity_flags(CLI::App& app);
// After parsing: the chosen subcommand's flags become this thread's verbosity.
void take_verbosity(const CLI::App& app);

Verbosity verbosity();
inline bool quiet() { return verbosity() == Verbosity::quiet; }
inline bool verbose() { return verbosity() == Verbosity::verbose; }

// Where a summary line goes: standard output, or nowhere (/dev/null) when quiet.
std::FILE* summary_file();

}  // namespace tfwarp
