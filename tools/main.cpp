// tfwarp: the command line. Parses, dispatches to one subcommand, and turns every failure into
// one line "tfwarp: error: <message>" on stderr with exit status 2.
#include <cstdio>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <map>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "av/atomic_file.hpp"
#include "av/file_set.hpp"
#include "command_table.hpp"
#include "commands.hpp"
#include "heap_reserve.hpp"
#include "motion_commands.hpp"
#include "suggest.hpp"
#include "sync_commands.hpp"
#include "verbosity.hpp"

namespace {

int print_error(std::string message) {
    for (char& c : message)
        if (c == '\n' || c == '\r') c = ' ';
    std::fprintf(stderr, "tfwarp: error: %s\n", message.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
    // Every audio section allocates and frees buffers of a few MB; left to its defaults glibc
    // hands them back to the kernel and faults them in again for the next section. Keeping them
    // costs a few MB and saves a good part of the CPU (bench/RESULTS.md, the speed profile).
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    tfwarp::reserve_heap_with_huge_pages(std::size_t{48} << 20);
#endif
    av::install_interrupt_cleanup();

    CLI::App app{
        "Time x frequency warping of audio and motion: change durations exactly, "
        "keep pitch and texture.",
        "tfwarp"};
    app.set_version_flag("--version", std::string("tfwarp ") + TFWARP_VERSION);
    app.require_subcommand(1);

    tfwarp::CommandTable commands = tfwarp::register_commands(app);
    commands["batch"] = tfwarp::add_batch_command(app);
    tfwarp::add_verbosity_flags(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
            return app.exit(e);  // --help, --version
        if (argc <= 1) return print_error(tfwarp::command_list(app));
        const std::string hint =
            tfwarp::parse_error_hint(app, std::vector<std::string>(argv + 1, argv + argc));
        return print_error(hint.empty() ? e.what() : hint);
    }
    tfwarp::take_verbosity(app);

    try {
        for (const CLI::App* sub : app.get_subcommands()) {
            // Every file the command reads and writes, its outputs committed together at the end.
            av::FileSet files;
            const int status = commands.at(sub->get_name())();
            if (status == 0) files.commit();
            return status;
        }
        return print_error("no subcommand given");
    } catch (const std::bad_alloc&) {
        return print_error("out of memory: an allocation failed (is the address space limited, ulimit -v?)");
    } catch (const std::system_error& e) {
        // A thread that cannot be started says only "Resource temporarily unavailable".
        if (e.code() == std::errc::resource_unavailable_try_again)
            return print_error(std::string("cannot start a worker thread (") + e.what() +
                               "): the limits on memory or processes are too low; try --threads 1");
        return print_error(e.what());
    } catch (const std::exception& e) {
        return print_error(e.what());
    } catch (...) {
        return print_error("unknown failure");
    }
}
