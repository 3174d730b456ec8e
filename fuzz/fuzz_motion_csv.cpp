// CSV parameter tracks on arbitrary bytes, with and without a given rate.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "av/error.hpp"
#include "av/motion_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    for (double rate : {0.0, 30.0}) {
        try {
            const av::CurveTable t = av::parse_motion_csv(text, "fuzz.csv", rate);
            const av::CurveTable again = av::parse_motion_csv(av::format_motion_csv(t), "again.csv", rate);
            if (again.frames() != t.frames() || again.names.size() != t.names.size()) __builtin_trap();
        } catch (const av::Error&) {}
    }
    return 0;
}
