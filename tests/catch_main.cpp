// The one translation unit that holds Catch2's main(); compiled once.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

int main(int argc, char* argv[]) {
    const int failures = Catch::Session().run(argc, argv);
    // Catch returns the number of failed assertions, and ctest reads exit code 4 as "skipped"
    // (tests/shared_data.hpp): any failure ends with 1, so four failures never read as a skip.
    return failures == 0 ? 0 : 1;
}
