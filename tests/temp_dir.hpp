#pragma once
// A fresh folder under $TMPDIR (or /tmp) for one test, removed with everything in it.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace tfwarp_test {

class TempDir {
public:
    TempDir() {
        const char* base = std::getenv("TMPDIR");
        std::string pattern = std::string(base && *base ? base : "/tmp") + "/tfwarp-test-XXXXXX";
        if (!mkdtemp(&pattern[0])) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::string& path() const { return path_; }
    std::string file(const std::string& name) const { return path_ + "/" + name; }

    // Names of every entry in the folder (hidden ones too), sorted.
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(path_))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    // Entries that look like a leftover AtomicFile temporary (".tfw<pid>-XXXXXX<.ext>"), or one
    // of the command's own hidden intermediates (".<name>.tmp-...").
    std::vector<std::string> temp_leftovers() const {
        std::vector<std::string> names;
        for (const auto& n : entries())
            if (n.rfind(".tfw", 0) == 0 ||
                (n.size() > 1 && n[0] == '.' && n.find(".tmp-") != std::string::npos))
                names.push_back(n);
        return names;
    }

private:
    std::string path_;
};

}  // namespace tfwarp_test
