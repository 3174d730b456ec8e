// The progress bar: drawn only when enabled, on a terminal, once the run has lasted; redrawn
// only when its percentage changes; its line ended once.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "progress_bar.hpp"

using tfwarp::ProgressBar;
using tfwarp::ProgressBarParams;

namespace {

// What `draw` writes through a bar with `params` (out replaced by a temporary file).
template <class Draw>
std::string drawn(ProgressBarParams params, Draw draw) {
    std::FILE* f = std::tmpfile();
    REQUIRE(f);
    params.out = f;
    {
        ProgressBar bar("tfwarp out.wav", params);
        draw(bar);
    }
    std::string text;
    std::rewind(f);
    for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
    std::fclose(f);
    return text;
}

std::size_t count(const std::string& s, char c) {
    std::size_t n = 0;
    for (char x : s) n += x == c;
    return n;
}

}  // namespace

TEST_CASE("the progress bar redraws on each new percentage and ends its line once", "[progress_bar]") {
    ProgressBarParams p;
    p.require_terminal = false;
    p.after_seconds = 0.0;
    const std::string text = drawn(p, [](ProgressBar& bar) {
        bar.update(1, 4);
        bar.update(1.001, 4);  // same percentage: not redrawn
        bar.update(2, 4);
        bar.update(4, 4);
    });
    CHECK(text.find("25%") != std::string::npos);
    CHECK(text.find("50%") != std::string::npos);
    CHECK(text.find("100%") != std::string::npos);
    CHECK(count(text, '\r') == 3);
    CHECK(count(text, '\n') == 1);
    CHECK(text.back() == '\n');
    const std::string unknown = drawn(p, [](ProgressBar& bar) { bar.update(12.5, 0); });
    CHECK(unknown.find("12.5") != std::string::npos);
}

TEST_CASE("the progress bar stays silent when disabled, off a terminal or for a short run",
          "[progress_bar]") {
    const auto feed = [](ProgressBar& bar) {
        for (int i = 0; i <= 10; ++i) bar.update(i, 10);
    };
    ProgressBarParams quiet;
    quiet.require_terminal = false;
    quiet.after_seconds = 0.0;
    quiet.enabled = false;
    CHECK(drawn(quiet, feed).empty());
    ProgressBarParams file;  // a temporary file is not a terminal
    file.after_seconds = 0.0;
    CHECK(drawn(file, feed).empty());
    ProgressBarParams short_run;
    short_run.require_terminal = false;
    short_run.after_seconds = 3600.0;
    CHECK(drawn(short_run, feed).empty());
}
