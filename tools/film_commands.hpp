#pragma once
// The commands whose output is a film (.mp4/.m4v/.mov/.mkv; design §12): a film fitted to a
// length or to a voice (its picture retimed, its audio warped by the same map), and a dub laid
// into a film (its picture copied packet for packet).
#include "audio_file_warp.hpp"
#include "commands.hpp"
#include "sync_commands.hpp"
#include "warp/time_map.hpp"

namespace tfwarp {

int run_stretch_film(const StretchRequest& request);
int run_info_film(const InfoRequest& request);
// Whether `path` is a film container holding a video stream (what `info` lists stream by stream).
bool has_picture(const std::string& path);
int run_sync_film(const SyncRequest& request);

// `align` into a film: the dub warped along `map` (dub -> guide seconds) laid into GUIDE's
// picture as its audio; the counts of the warp, as if written to an audio file.
AudioFileWarpResult lay_aligned_dub(const AlignRequest& request, AudioFileInput& dub,
                                    const warp::TimeMap& map);

// Throws av::Error when OUT is not a film although film-only options were asked for.
void check_film_only_options(const std::string& output, const FilmOptions& options);

}  // namespace tfwarp
