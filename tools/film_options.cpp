#include "film_options.hpp"

#include "av/film.hpp"

namespace tfwarp {

void add_film_encode_options(CLI::App* cmd, FilmOptions& o) {
    cmd->add_option("--frames", o.frames,
                    "film: each output frame is the nearest input frame (default) or a blend of two")
        ->check(CLI::IsMember({"nearest", "blend"}));
    cmd->add_option("--crf", o.crf, "film: x264 constant rate factor, 0 (lossless) .. 51")
        ->capture_default_str()
        ->check(CLI::Range(0, 51));
    cmd->add_option("--preset", o.preset, "film: x264 preset, ultrafast .. placebo")
        ->capture_default_str()
        ->check(CLI::IsMember(av::x264_presets()));
}

void add_film_audio_options(CLI::App* cmd, FilmOptions& o) {
    cmd->add_flag("--keep-original", o.keep_original,
                  "film output: keep the film's own audio as further tracks after the new one");
    cmd->add_option("--language", o.language, "film output: language of the new audio track (ISO 639-2)")
        ->type_name("xxx")
        ->check(CLI::Validator(
            [](std::string& s) -> std::string {
                if (s.size() != 3) return "a three-letter ISO 639-2 code such as eng";
                for (char c : s)
                    if (c < 'a' || c > 'z') return "a three-letter ISO 639-2 code such as eng";
                return "";
            },
            "xxx"));
}

}  // namespace tfwarp
