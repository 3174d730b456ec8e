#include "tfwarp/error.hpp"

#include "tfwarp/version.hpp"

namespace tfwarp {

Error::Error(const std::string& message) : std::runtime_error(message) {}

FileError::FileError(const std::string& message) : Error(message) {}

const char* version() { return TFWARP_VERSION_STRING; }

}  // namespace tfwarp
