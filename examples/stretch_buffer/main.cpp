// A buffer of a synthetic tone stretched to 1.5 times its length, whole pitch periods repeated:
// checks the exact output length and that the tone's period is kept.
#include <tfwarp/tfwarp.hpp>

#include <cmath>
#include <cstdio>
#include <string>

int main() {
    const double rate = 44100.0, hz = 220.0;
    tfwarp::Audio tone{rate, {std::vector<float>(44100)}};
    for (std::size_t i = 0; i < tone.frames(); ++i)
        tone.channels[0][i] =
            static_cast<float>(0.5 * std::sin(2 * M_PI * hz * static_cast<double>(i) / rate));

    const tfwarp::Audio out = tfwarp::stretch(tone, tfwarp::StretchTarget::by_factor(1.5));
    const tfwarp::Cycle cycle = tfwarp::find_cycle(out);
    std::printf("tfwarp %s: %zu -> %zu frames, period %.2f samples (input %.2f)\n", tfwarp::version(),
                tone.frames(), out.frames(), cycle.frames, rate / hz);
    if (out.frames() != 66150 || !cycle.found || std::abs(cycle.frames - rate / hz) > 0.5) return 1;

    // Beyond 0.25 .. 4 audio is stretched with a warning (the command prints it); beyond
    // 0.05 .. 20 it is refused.
    const std::string warning =
        tfwarp::quality_warning(tone.frames(), rate, tfwarp::StretchTarget::by_factor(9.0));
    if (warning.empty()) return 1;
    std::printf("warning as expected: %s\n", warning.c_str());
    try {
        tfwarp::stretch(tone, tfwarp::StretchTarget::by_factor(25.0));
        return 1;
    } catch (const tfwarp::Error& e) {
        std::printf("refused as expected: %s\n", e.what());
    }
    return 0;
}
