// av::FileSet: outputs told apart from inputs and from each other by identity, not spelling,
// and committed together.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/text_file.hpp"
#include "temp_dir.hpp"

using tfwarp_test::TempDir;

namespace {

void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool exists(const std::string& path) {
    struct stat st {};
    return lstat(path.c_str(), &st) == 0;
}

}  // namespace

TEST_CASE("FileSet refuses an output that is an input or another output under any name", "[file_set]") {
    TempDir dir;
    write_file(dir.file("in.wav"), "input");
    REQUIRE(mkdir(dir.file("sub").c_str(), 0755) == 0);
    REQUIRE(symlink(dir.file("in.wav").c_str(), dir.file("link.json").c_str()) == 0);
    REQUIRE(link(dir.file("in.wav").c_str(), dir.file("hard.json").c_str()) == 0);
    const std::string in = dir.file("in.wav");
    for (const std::string& out :
         {in, dir.file("link.json"), dir.file("hard.json"), dir.file("sub/../in.wav")})
        CHECK_THROWS_WITH(av::declare_files({in}, {out}), Catch::Contains("is the same file as the input"));
    // Not made yet: the resolved path decides.
    CHECK_THROWS_WITH(av::declare_files({in}, {dir.file("o.wav"), dir.file("sub/../o.wav")}),
                      Catch::Contains("is the same file as the output"));
    CHECK_THROWS_WITH(av::declare_files({}, {"-", "-"}), Catch::Contains("standard output"));
    CHECK_NOTHROW(av::declare_files({in, in, "-"}, {dir.file("o.wav"), dir.file("r.json"), "-"}));
}

TEST_CASE("FileSet refuses an input read after it was claimed as an output", "[file_set]") {
    TempDir dir;
    av::FileSet files;
    av::AtomicFile out(dir.file("o.csv"));
    write_file(out.temp_path(), "0,0\n");
    out.commit();
    CHECK_FALSE(exists(dir.file("o.csv")));  // staged only
    CHECK(av::finished_output_path(dir.file("o.csv")) == out.temp_path());
    write_file(dir.file("o.csv"), "previous");
    CHECK_THROWS_WITH(av::read_text_file(dir.path() + "/./o.csv"),
                      Catch::Contains("is the same file as the output"));
}

TEST_CASE("FileSet commits every output together, or none of them", "[file_set]") {
    TempDir dir;
    write_file(dir.file("a.txt"), "previous a");
    {
        av::FileSet files;
        av::write_text_file(dir.file("a.txt"), "new a");
        av::write_text_file(dir.file("b.txt"), "new b");
        CHECK(read_file(dir.file("a.txt")) == "previous a");
        CHECK_FALSE(exists(dir.file("b.txt")));
        CHECK_THROWS_WITH(av::write_text_file(dir.file("./b.txt"), "b again"),
                          Catch::Contains("is the same file as the output"));
        // Destroyed without commit (the command failed): nothing replaced, nothing left.
    }
    CHECK(dir.entries() == std::vector<std::string>{"a.txt"});
    CHECK(read_file(dir.file("a.txt")) == "previous a");
    {
        av::FileSet files;
        av::write_text_file(dir.file("a.txt"), "new a");
        av::write_text_file(dir.file("b.txt"), "new b");
        files.commit();
    }
    CHECK(read_file(dir.file("a.txt")) == "new a");
    CHECK(read_file(dir.file("b.txt")) == "new b");
    CHECK(dir.temp_leftovers().empty());
    CHECK(av::FileSet::current() == nullptr);
}

TEST_CASE("FileSet of a batch: a job may not write what another job reads or writes", "[file_set]") {
    TempDir dir;
    write_file(dir.file("jobs.csv"), "jobs");
    write_file(dir.file("in.wav"), "input");
    av::FileSet batch;
    batch.add_input(dir.file("jobs.csv"));
    {
        av::FileSet job(&batch);
        job.declare({dir.file("in.wav")}, {dir.file("x.wav")});
    }
    av::FileSet second(&batch);
    CHECK_THROWS_WITH(second.declare({dir.file("in.wav")}, {dir.file("./x.wav")}),
                      Catch::Contains("is the same file as the output"));
    CHECK_THROWS_WITH(second.declare({}, {dir.file("jobs.csv")}),
                      Catch::Contains("is the same file as the input"));
    CHECK_THROWS_WITH(second.declare({}, {dir.file("in.wav")}),
                      Catch::Contains("is the same file as the input"));
    CHECK_THROWS_WITH(second.add_input(dir.file("x.wav")), Catch::Contains("is the same file as the output"));
    CHECK_NOTHROW(second.declare({dir.file("in.wav")}, {dir.file("y.wav")}));
}
