#include "suggest.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace tfwarp {
namespace {

// Names of every subcommand, and of every option of `command` and of its parent (--help).
std::vector<std::string> subcommand_names(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        names.push_back(sub->get_name());
    return names;
}

std::vector<std::string> option_names(const CLI::App& command) {
    std::vector<std::string> names;
    for (const CLI::Option* opt : command.get_options()) {
        for (const std::string& l : opt->get_lnames()) names.push_back("--" + l);
        for (const std::string& s : opt->get_snames()) names.push_back("-" + s);
    }
    return names;
}

bool looks_like_option(const std::string& word) {
    if (word.size() < 2 || word[0] != '-') return false;
    char* end = nullptr;
    std::strtod(word.c_str(), &end);
    if (end && *end == '\0') return false;  // "-1", "-0.5", "-inf": values
    const char c = word[1] == '-' ? (word.size() > 2 ? word[2] : '\0') : word[1];
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

std::string with_usage(const std::string& hint, const CLI::App& command) {
    const std::string usage = usage_line(command, command.get_parent() ? "tfwarp" : "");
    return usage.empty() ? hint : hint + " (usage: " + usage + ")";
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::optional<std::string> nearest_name(const std::string& word, const std::vector<std::string>& candidates) {
    const std::string bare = word.substr(0, word.find('='));
    const std::size_t letters = bare.size() - std::min<std::size_t>(bare.find_first_not_of('-'), bare.size());
    const std::size_t limit = std::clamp<std::size_t>(letters / 3, 1, 3);
    std::optional<std::string> best;
    std::size_t best_distance = limit + 1;
    for (const std::string& c : candidates) {
        const std::size_t d = edit_distance(bare, c);
        if (d > 0 && d < best_distance) {
            best = c;
            best_distance = d;
        }
    }
    return best;
}

std::string command_list(const CLI::App& app) {
    std::string list;
    for (const std::string& name : subcommand_names(app)) list += (list.empty() ? "" : ", ") + name;
    return "no command given; the commands are: " + list + " (tfwarp COMMAND --help says more)";
}

std::string usage_line(const CLI::App& command, const std::string& parents) {
    std::istringstream help(command.help(parents));
    for (std::string line; std::getline(help, line);) {
        const std::size_t at = line.find("Usage:");
        if (at != std::string::npos) return line.substr(at + 7);
    }
    return "";
}

std::string parse_error_hint(const CLI::App& app, const std::vector<std::string>& args) {
    if (args.empty()) return "";
    const std::vector<std::string> commands = subcommand_names(app);
    if (std::find(commands.begin(), commands.end(), args.front()) == commands.end()) {
        if (looks_like_option(args.front())) return "";
        const std::optional<std::string> near = nearest_name(args.front(), commands);
        return near ? with_usage("unknown command '" + args.front() + "': did you mean '" + *near + "'?", app)
                    : "";
    }
    const auto chosen = app.get_subcommands([&](const CLI::App* s) { return s->get_name() == args.front(); });
    if (chosen.empty()) return "";
    const CLI::App* command = chosen.front();
    std::vector<std::string> options = option_names(*command);
    for (std::size_t i = 1; i < args.size(); ++i) {
        const std::string& word = args[i];
        if (word == "--") break;
        if (!looks_like_option(word)) continue;
        const std::string bare = word.substr(0, word.find('='));
        if (std::find(options.begin(), options.end(), bare) != options.end()) continue;
        const std::optional<std::string> near = nearest_name(bare, options);
        if (near) return with_usage("unknown option '" + bare + "': did you mean '" + *near + "'?", *command);
        return with_usage("unknown option '" + bare + "'", *command);
    }
    return "";
}

}  // namespace tfwarp
