#pragma once
// Errors at file boundaries: the message names the file (and line, where there is one) and
// the problem, ready to print after "tfwarp: error: ".
#include <stdexcept>
#include <string>

namespace av {

struct Error : std::runtime_error {
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace av
