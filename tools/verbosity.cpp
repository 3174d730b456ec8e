#include "verbosity.hpp"

namespace tfwarp {
namespace {

thread_local Verbosity current = Verbosity::normal;

}  // namespace

void add_verbosity_flags(CLI::App& app) {
    for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        if (!sub->get_option_no_throw("--quiet"))
            sub->add_flag("-q,--quiet", "no summary line or progress bar (errors and warnings stay)");
        if (!sub->get_option_no_throw("--verbose"))
            sub->add_flag("-v,--verbose", "also say what each stage took")->excludes("--quiet");
    }
}

void take_verbosity(const CLI::App& app) {
    current = Verbosity::normal;
    for (const CLI::App* sub : app.get_subcommands()) {
        if (sub->count("--quiet") > 0) current = Verbosity::quiet;
        if (sub->count("--verbose") > 0) current = Verbosity::verbose;
    }
}

Verbosity verbosity() { return current; }

std::FILE* summary_file() {
    if (!quiet()) return stdout;
    // Opened once and kept: a summary may be printed by every job of a batch.
    static std::FILE* const nowhere = std::fopen("/dev/null", "w");
    return nowhere ? nowhere : stdout;
}

}  // namespace tfwarp
