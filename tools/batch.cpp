// tfwarp batch JOBS.csv [-j N] [--shard K/N]: every line a tfwarp job, run on N threads in this
// process. A failing job is reported and the others still run; exit 0 only when every job
// succeeded (1 when some failed, 2 when the jobs file itself is bad).
//
// Beyond one machine, the same file splits into independent pieces for any scheduler:
// `--shard K/N` runs the lines whose job index is K modulo N (see README, "Batch").
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <tuple>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/jobs_csv.hpp"
#include "command_table.hpp"
#include "commands.hpp"
#include "progress_bar.hpp"
#include "warp/thread_pool.hpp"
#include "worker_threads.hpp"

namespace tfwarp {

namespace {

struct BatchRequest {
    std::string jobs;
    unsigned threads = 0;  // 0 = all cores
    std::string shard;     // "K/N"
    bool quiet = false;
};

struct JobOutcome {
    bool ok = false;
    std::string message;
    double seconds = 0.0;
};

std::string join(const std::vector<std::string>& words) {
    std::string s;
    for (const std::string& w : words) s += (s.empty() ? "" : " ") + w;
    return s;
}

void parse_shard(const std::string& text, std::size_t& index, std::size_t& count) {
    index = 0;
    count = 1;
    if (text.empty()) return;
    const auto slash = text.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument("");
        index = std::stoul(text.substr(0, slash));
        count = std::stoul(text.substr(slash + 1));
    } catch (const std::exception&) {
        throw av::Error("--shard wants K/N, e.g. 0/4");
    }
    if (count == 0 || index >= count) throw av::Error("--shard K/N needs 0 <= K < N");
}

// Jobs run at once: two of them on standard input or output would interleave one stream.
void check_standard_streams(const std::vector<av::JobLine>& jobs, const std::string& name) {
    const av::JobLine* reader = nullptr;
    const av::JobLine* writer = nullptr;
    for (const av::JobLine& job : jobs) {
        const bool reads = job.args.size() > 1 && job.args[1] == "-";
        const bool writes = job.args.size() > 2 && job.args[2] == "-";
        for (auto [uses, first, stream] :
             {std::tuple{reads, &reader, "input"}, {writes, &writer, "output"}}) {
            if (!uses) continue;
            if (*first)
                throw av::Error(name + ":" + std::to_string(job.line) + ": standard " + stream +
                                " (-) is already used by the job of line " + std::to_string((*first)->line) +
                                "; jobs run at once, so only one may use it");
            *first = &job;
        }
    }
}

int run_batch(const BatchRequest& req) {
    std::vector<av::JobLine> jobs = av::read_jobs_csv(req.jobs);
    if (jobs.empty()) throw av::Error(req.jobs + ": no jobs in the file");
    std::size_t shard_index = 0, shard_count = 1;
    parse_shard(req.shard, shard_index, shard_count);
    std::vector<av::JobLine> mine;
    for (std::size_t i = 0; i < jobs.size(); ++i)
        if (i % shard_count == shard_index) mine.push_back(std::move(jobs[i]));
    for (const av::JobLine& job : mine)
        if (job.args.front() == "batch")
            throw av::Error(req.jobs + ":" + std::to_string(job.line) + ": a job may not be a batch");
    check_standard_streams(mine, req.jobs);
    // Every job's files against the others' and the jobs file (read into this set).
    av::FileSet* const batch_files = av::FileSet::current();

    unsigned threads = req.threads ? req.threads : usable_cores();
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, mine.size())));

    std::vector<JobOutcome> outcomes(mine.size());
    std::atomic<std::size_t> done{0};
    std::mutex print_mutex;
    // One bar for the batch, in jobs; the jobs' own bars stay off (ProgressBarsOff).
    ProgressBarParams bar_params;
    bar_params.enabled = !req.quiet && !quiet();
    ProgressBar bar("tfwarp batch", bar_params);
    // Each thread takes the next job; a job's failure is its outcome, never an exception.
    warp::parallel_for(mine.size(), threads, [&](std::size_t i, std::size_t) {
        const ProgressBarsOff no_job_bars;
        const auto start = std::chrono::steady_clock::now();
        JobOutcome& out = outcomes[i];
        try {
            // One thread per job: the jobs already share the cores.
            const int status = run_command_line(mine[i].args, 1, batch_files);
            out.ok = status == 0;
            if (!out.ok) out.message = "exit status " + std::to_string(status);
        } catch (const std::exception& e) {
            out.message = e.what();
        } catch (...) {
            out.message = "unknown failure";
        }
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const std::size_t finished = ++done;
        std::lock_guard<std::mutex> lock(print_mutex);
        if (!req.quiet || !out.ok) {
            char line[160];
            std::snprintf(line, sizeof line, "tfwarp batch: [%zu/%zu] line %zu %s (%.2f s)%s", finished,
                          mine.size(), mine[i].line, out.ok ? "ok" : "FAILED", out.seconds,
                          out.ok ? "" : ": ");
            bar.print_above(line + out.message + "\n");
        }
        bar.update(static_cast<double>(finished), static_cast<double>(mine.size()));
    });
    bar.finish();

    std::size_t failed = 0;
    for (std::size_t i = 0; i < mine.size(); ++i) {
        if (outcomes[i].ok) continue;
        ++failed;
        std::printf("failed: %s:%zu: %s: %s\n", req.jobs.c_str(), mine[i].line, join(mine[i].args).c_str(),
                    outcomes[i].message.c_str());
    }
    std::printf("batch: %zu jobs on %u threads, %zu ok, %zu failed\n", mine.size(), threads,
                mine.size() - failed, failed);
    return failed ? 1 : 0;
}

}  // namespace

RunCommand add_batch_command(CLI::App& app) {
    auto req = std::make_shared<BatchRequest>();
    CLI::App* cmd = app.add_subcommand("batch", "Run many tfwarp jobs from a CSV file on all cores");
    cmd->add_option("JOBS", req->jobs, "CSV: command,input,output,options per line")->required();
    cmd->add_option("-j,--jobs", req->threads, "Threads (default: every core this process may use)")
        ->check(CLI::Range(1u, 1024u));
    cmd->add_option("--shard", req->shard,
                    "Run only job K of every N (K/N, 0-based), for cluster array jobs");
    cmd->add_flag("-q,--quiet", req->quiet, "Report only failed jobs while running");
    return [req]() { return run_batch(*req); };
}

}  // namespace tfwarp
