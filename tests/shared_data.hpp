#pragma once
// Tests that read the real motion files in ../shared/media/motion (never copied into the
// project). Outside CI a missing folder skips the test; with CI set it fails, so a CI run can
// never pass by silently testing nothing.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

// The folder of real motion files. When it is missing outside CI: under ctest, which runs one
// test case a process and sets TFWARP_SKIP_EXIT_CODE, the process ends with that code so that
// ctest counts the test as skipped (Catch2 2 has no skip of its own); run by hand, a warning
// and "" (the caller returns). Call inside a TEST_CASE.
inline std::string shared_media_dir() {
    const std::string dir = TFWARP_SOURCE_DIR "/../shared/media/motion";
    std::error_code ec;
    if (std::filesystem::is_directory(dir, ec)) return dir;
    const char* ci = std::getenv("CI");
    if (ci && *ci) FAIL("shared test data missing in CI: " << dir);
    if (const char* code = std::getenv("TFWARP_SKIP_EXIT_CODE")) {
        std::fprintf(stderr, "skipped: shared test data not found at %s\n", dir.c_str());
        std::fflush(nullptr);
        std::exit(std::atoi(code));
    }
    WARN("skipped: shared test data not found at " << dir);
    return "";
}
