#pragma once
// Tests that read the real motion files in ../shared/media/motion (never copied into the
// project). Outside CI a missing folder skips the test with a message; with CI set it fails,
// so a CI run can never pass by silently testing nothing.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

// The folder of real motion files, or "" when it is missing outside CI (the caller returns).
// Call inside a TEST_CASE.
inline std::string shared_media_dir() {
    const std::string dir = TFWARP_SOURCE_DIR "/../shared/media/motion";
    std::error_code ec;
    if (std::filesystem::is_directory(dir, ec)) return dir;
    const char* ci = std::getenv("CI");
    if (ci && *ci) FAIL("shared test data missing in CI: " << dir);
    WARN("skipped: shared test data not found at " << dir);
    return "";
}
