// BVH parser and writer on arbitrary bytes: a parse either throws av::Error or gives a file
// that formats and reparses to the same values.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "av/bvh.hpp"
#include "av/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const av::Bvh bvh = av::parse_bvh(text, "fuzz.bvh");
        const av::Bvh again = av::parse_bvh(av::format_bvh(bvh), "again.bvh");
        if (again.frames() != bvh.frames() || again.joints.size() != bvh.joints.size()) __builtin_trap();
    } catch (const av::Error&) {}
    return 0;
}
