#include "command_table.hpp"

#include <algorithm>
#include <stdexcept>

#include "av/file_set.hpp"
#include "motion_commands.hpp"
#include "suggest.hpp"
#include "sync_commands.hpp"
#include "verbosity.hpp"

namespace tfwarp {

CommandTable register_commands(CLI::App& app) {
    CommandTable commands;
    commands["stretch"] = add_stretch_command(app);
    commands["cycle"] = add_cycle_command(app);
    commands["info"] = add_info_command(app);
    commands["loop"] = add_loop_command(app);
    commands["sync"] = add_sync_command(app);
    commands["align"] = add_align_command(app);
    commands["preview"] = add_preview_command(app);
    commands["plot"] = add_plot_command(app);
    return commands;
}

int run_command_line(const std::vector<std::string>& args, unsigned threads, av::FileSet* batch_files) {
    CLI::App app{"tfwarp job", "tfwarp"};
    app.require_subcommand(1);
    const CommandTable commands = register_commands(app);
    add_verbosity_flags(app);
    std::vector<std::string> words = args;
    if (threads > 0 && !words.empty()) {
        const std::string& name = words.front();
        const auto subs = app.get_subcommands([&](const CLI::App* s) { return s->get_name() == name; });
        const bool takes = !subs.empty() && subs.front()->get_option_no_throw("--threads") != nullptr;
        const bool given = std::any_of(words.begin(), words.end(), [](const std::string& w) {
            return w == "--threads" || w.rfind("--threads=", 0) == 0;
        });
        if (takes && !given) words.insert(words.end(), {"--threads", std::to_string(threads)});
    }
    // CLI11 takes a vector in reverse order.
    std::vector<std::string> reversed(words.rbegin(), words.rend());
    try {
        app.parse(reversed);
    } catch (const CLI::ParseError& e) {
        // --help and --version come out as "errors" whose text is meant for the programmer.
        if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
            throw std::runtime_error("--help and --version are not jobs: a job line runs a command");
        const std::string hint = parse_error_hint(app, args);
        throw std::runtime_error(hint.empty() ? e.what() : hint);
    }
    take_verbosity(app);
    for (const CLI::App* sub : app.get_subcommands()) {
        av::FileSet files(batch_files);
        const int status = commands.at(sub->get_name())();
        if (status == 0) files.commit();
        return status;
    }
    throw std::runtime_error("no subcommand given");
}

}  // namespace tfwarp
