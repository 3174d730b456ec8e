#pragma once
// Two exceptions: Error for a request the engine refuses (a factor out of range, an empty
// buffer), with the message the tfwarp command prints for the same mistake; FileError, an Error
// too, for a file that cannot be read or written (the message names the file, and the line
// where there is one).
#include <stdexcept>
#include <string>

#include "tfwarp/export.hpp"

namespace tfwarp {

struct TFWARP_API Error : std::runtime_error {
    explicit Error(const std::string& message);
};

struct TFWARP_API FileError : Error {
    explicit FileError(const std::string& message);
};

}  // namespace tfwarp
