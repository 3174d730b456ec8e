#pragma once
// One exception type for every precondition a caller can violate with user-supplied data
// (an empty time map, a factor out of range). Tools catch it at the boundary and print it.
#include <stdexcept>
#include <string>

namespace warp {

struct Error : std::runtime_error {
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace warp
