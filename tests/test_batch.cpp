// Batch jobs: the job file format, and `tfwarp batch` running jobs in parallel with one
// failing job reported while the others still finish.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "av/error.hpp"
#include "av/jobs_csv.hpp"
#include "cli_run.hpp"
#include "temp_dir.hpp"

namespace {

int exit_status(const std::string& cmd) {
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace

TEST_CASE("job lines split into command, input, output and options", "[batch]") {
    const auto jobs = av::parse_jobs_csv(
        "command,input,output,options\r\n"
        "# comment\n"
        "\n"
        "stretch,a.wav,b.wav,--factor 2 --report \"my report.json\"\n"
        "cycle,walk.bvh,,--json\n"
        "\"info\",\"x, y.wav\"\n",
        "jobs.csv");
    REQUIRE(jobs.size() == 3);
    REQUIRE(jobs[0].line == 4);
    REQUIRE(jobs[0].args == std::vector<std::string>{"stretch", "a.wav", "b.wav", "--factor", "2", "--report",
                                                     "my report.json"});
    REQUIRE(jobs[1].args == std::vector<std::string>{"cycle", "walk.bvh", "--json"});
    REQUIRE(jobs[2].args == std::vector<std::string>{"info", "x, y.wav"});
}

TEST_CASE("malformed job lines name the line", "[batch]") {
    REQUIRE_THROWS_WITH(av::parse_jobs_csv("stretch\n", "j.csv"), Catch::Contains("j.csv:1:"));
    REQUIRE_THROWS_WITH(av::parse_jobs_csv("ok,a.wav\nstretch,\"a.wav\n", "j.csv"),
                        Catch::Contains("j.csv:2:"));
    REQUIRE_THROWS_WITH(av::parse_jobs_csv("a,b,c,d,e\n", "j.csv"), Catch::Contains("four fields"));
}

TEST_CASE("batch runs every job on several threads and reports the one that fails", "[batch][cli]") {
    tfwarp_test::TempDir dir;
    const std::string media = std::string(TFWARP_SOURCE_DIR) + "/media/";
    {
        std::ofstream jobs(dir.file("jobs.csv"));
        jobs << "command,input,output,options\n";
        for (int i = 0; i < 6; ++i)
            jobs << "stretch," << media << "tone.wav," << dir.file("out" + std::to_string(i) + ".wav")
                 << ",--factor 1." << i << "\n";
        jobs << "stretch," << dir.file("missing.wav") << "," << dir.file("never.wav") << ",--factor 2\n";
    }
    const std::string cmd = std::string(TFWARP_BINARY) + " batch " + dir.file("jobs.csv") + " -j 2 > " +
                            dir.file("stdout.txt") + " 2> " + dir.file("stderr.txt");
    REQUIRE(exit_status(cmd) == 1);
    for (int i = 0; i < 6; ++i)
        REQUIRE(std::filesystem::exists(dir.file("out" + std::to_string(i) + ".wav")));
    REQUIRE_FALSE(std::filesystem::exists(dir.file("never.wav")));
    std::ifstream out(dir.file("stdout.txt"));
    const std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
    REQUIRE_THAT(text, Catch::Contains("7 jobs on 2 threads, 6 ok, 1 failed"));
    REQUIRE_THAT(text, Catch::Contains("jobs.csv:8:"));
    REQUIRE(dir.temp_leftovers().empty());
}

TEST_CASE("batch with --shard runs only its share, and a bad jobs file exits 2", "[batch][cli]") {
    tfwarp_test::TempDir dir;
    const std::string media = std::string(TFWARP_SOURCE_DIR) + "/media/";
    {
        std::ofstream jobs(dir.file("jobs.csv"));
        for (int i = 0; i < 4; ++i)
            jobs << "stretch," << media << "clicks.wav," << dir.file("s" + std::to_string(i) + ".wav")
                 << ",--factor 1.5\n";
    }
    REQUIRE(exit_status(std::string(TFWARP_BINARY) + " batch " + dir.file("jobs.csv") +
                        " --shard 1/2 -q > /dev/null 2>&1") == 0);
    REQUIRE_FALSE(std::filesystem::exists(dir.file("s0.wav")));
    REQUIRE(std::filesystem::exists(dir.file("s1.wav")));
    REQUIRE_FALSE(std::filesystem::exists(dir.file("s2.wav")));
    REQUIRE(std::filesystem::exists(dir.file("s3.wav")));
    REQUIRE(exit_status(std::string(TFWARP_BINARY) + " batch " + dir.file("nope.csv") + " 2> /dev/null") ==
            2);
    REQUIRE(exit_status(std::string(TFWARP_BINARY) + " batch " + dir.file("jobs.csv") +
                        " --shard 2/2 2> /dev/null") == 2);
}

TEST_CASE("batch's default thread count is the CPU set it may run on, not the machine's cores",
          "[batch][cli]") {
    if (exit_status("command -v taskset > /dev/null 2>&1") != 0) {
        if (std::getenv("CI")) FAIL("taskset (util-linux) is missing");
        WARN("taskset missing: skipped");
        return;
    }
    tfwarp_test::TempDir dir;
    const std::string media = std::string(TFWARP_SOURCE_DIR) + "/media/";
    {
        std::ofstream jobs(dir.file("jobs.csv"));
        for (int i = 0; i < 3; ++i)
            jobs << "stretch," << media << "tone.wav," << dir.file("t" + std::to_string(i) + ".wav")
                 << ",--factor 1.25\n";
    }
    REQUIRE(exit_status("taskset -c 0 " + std::string(TFWARP_BINARY) + " batch " + dir.file("jobs.csv") +
                        " -q > " + dir.file("stdout.txt") + " 2>&1") == 0);
    std::ifstream out(dir.file("stdout.txt"));
    const std::string text((std::istreambuf_iterator<char>(out)), std::istreambuf_iterator<char>());
    REQUIRE_THAT(text, Catch::Contains("3 jobs on 1 threads"));
}

TEST_CASE("batch runs each job on one thread unless the job line asks for more", "[batch][cli]") {
    // The jobs already share the cores: a job's own threads would oversubscribe them.
    tfwarp_test::TempDir dir;
    const std::string media = std::string(TFWARP_SOURCE_DIR) + "/media/";
    {
        std::ofstream jobs(dir.file("jobs.csv"));
        jobs << "stretch," << media << "voice.wav," << dir.file("a.wav") << ",--factor 1.5 --report "
             << dir.file("a.json") << "\n";
        jobs << "stretch," << media << "voice.wav," << dir.file("b.wav")
             << ",--factor 1.5 --threads 3 --report " << dir.file("b.json") << "\n";
        jobs << "stretch," << media << "walk.bvh," << dir.file("w.bvh") << ",--factor 2 --report "
             << dir.file("w.json") << "\n";
    }
    const tfwarp_test::Run batch = tfwarp_test::run_tfwarp({"batch", dir.file("jobs.csv"), "-j", "2", "-q"});
    INFO(batch.err);
    REQUIRE(batch.status == 0);
    CHECK_THAT(tfwarp_test::slurp(dir.file("a.json")), Catch::Contains("\"threads\": 1,"));
    CHECK_THAT(tfwarp_test::slurp(dir.file("b.json")), Catch::Contains("\"threads\": 3,"));
    CHECK_THAT(tfwarp_test::slurp(dir.file("w.json")), Catch::Contains("\"threads\": 1,"));
    // The same job outside batch with --threads 2 writes the same bytes.
    const tfwarp_test::Run direct =
        tfwarp_test::run_tfwarp({"stretch", media + "voice.wav", dir.file("c.wav"), "--factor", "1.5",
                                 "--threads", "2", "--report", dir.file("c.json")});
    REQUIRE(direct.status == 0);
    CHECK_THAT(tfwarp_test::slurp(dir.file("c.json")), Catch::Contains("\"threads\": 2,"));
    CHECK(tfwarp_test::slurp(dir.file("c.wav")) == tfwarp_test::slurp(dir.file("a.wav")));
}
