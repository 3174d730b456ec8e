// stream_file IN OUT FACTOR: IN stretched by FACTOR into OUT block by block, never holding the
// whole file: read a block, push it, pull what is ready, write it.
#include <tfwarp/tfwarp.hpp>

#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: stream_file IN OUT FACTOR\n");
        return 2;
    }
    try {
        tfwarp::AudioFileReader in(argv[1]);
        const tfwarp::AudioFileInfo& info = in.info();
        tfwarp::StreamStretcher stretcher(info.channels, info.rate, std::atof(argv[3]));
        tfwarp::AudioFileWriter out(argv[2], info.channels, info.rate, info.format_code);

        std::vector<std::vector<float>> block, ready;
        std::vector<const float*> planar(info.channels);
        const auto drain = [&] {
            ready.assign(info.channels, {});
            if (const std::size_t n = stretcher.pull(ready)) out.write(ready, 0, n);
        };
        for (;;) {
            block.assign(info.channels, {});
            const std::size_t n = in.read(block, 8192);
            if (n == 0) break;
            for (std::size_t c = 0; c < info.channels; ++c) planar[c] = block[c].data();
            stretcher.push(planar.data(), n);
            drain();
        }
        stretcher.finish();
        drain();
        out.finish();
        std::printf("%s -> %s: %lld -> %lld frames\n", argv[1], argv[2], stretcher.input_frames(),
                    stretcher.output_frames());
    } catch (const tfwarp::Error& e) {
        std::fprintf(stderr, "stream_file: error: %s\n", e.what());
        return 2;
    }
    return 0;
}
