# av: file formats and media, one folder per kind. The core (libsndfile, BVH/CSV text, files)
# is linked into tfwarp; media/ (FFmpeg: decoding containers, MP4 writing) and draw/ (cairo:
# preview frames, plots) are the media plugin libtfwarp_media.so, which tfwarp dlopen()s on
# first use (av/media_plugin.hpp): loading FFmpeg and cairo's libraries would cost every run
# CPU time that only those commands need.
set(AV_AUDIO_SOURCES
  src/audio/audio_file.cpp
  src/audio/audio_input.cpp
  src/audio/audio_stream.cpp
  src/audio/media_info.cpp
  src/audio/pipe_wav_sink.cpp
  src/audio/sndfile_handle.cpp
  src/audio/stderr_silence.cpp
  src/audio/wav_declared_size.cpp)
set(AV_MOTION_SOURCES
  src/motion/bvh_reader.cpp
  src/motion/bvh_writer.cpp
  src/motion/frame_time_snap.cpp
  src/motion/motion_clip.cpp
  src/motion/motion_csv_reader.cpp
  src/motion/motion_csv_writer.cpp)
set(AV_TEXT_SOURCES
  src/text/csv_lines.cpp
  src/text/jobs_csv.cpp
  src/text/markers_csv.cpp
  src/text/number_text.cpp
  src/text/plain_decimal.cpp
  src/text/text_file.cpp
  src/text/time_map_file.cpp)
set(AV_IO_SOURCES
  src/io/atomic_file.cpp
  src/io/file_set.cpp
  src/io/mapped_file.cpp
  src/io/media_plugin.cpp
  src/io/temp_registry.cpp)
set(AV_MEDIA_SOURCES
  src/media/aac_track_encoder.cpp
  src/media/film_copy.cpp
  src/media/film_probe.cpp
  src/media/film_retime.cpp
  src/media/media_audio.cpp
  src/media/media_input.cpp
  src/media/mp4_writer.cpp
  src/media/output_container.cpp
  src/media/picture_window.cpp
  src/media/stream_copy.cpp
  src/media/video_frames.cpp
  src/media/x264_encoder.cpp)
set(AV_DRAW_SOURCES
  src/draw/canvas.cpp
  src/draw/curve_panel.cpp
  src/draw/film_picture.cpp
  src/draw/plot.cpp
  src/draw/preview.cpp
  src/draw/skeleton_renderer.cpp)

add_library(av STATIC ${AV_AUDIO_SOURCES} ${AV_MOTION_SOURCES} ${AV_TEXT_SOURCES} ${AV_IO_SOURCES})
set_target_properties(av PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(av PRIVATE -fno-semantic-interposition)
target_include_directories(av PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${FAST_FLOAT_INCLUDE})
target_link_libraries(av PUBLIC libwarp nlohmann_json::nlohmann_json
                         PRIVATE PkgConfig::SNDFILE fmt::fmt Threads::Threads ${CMAKE_DL_LIBS})
# The loader looks next to the running executable first, then in the library folder of its
# prefix (installed, packaging/install.cmake), then here (tests, fuzz targets).
set_source_files_properties(src/io/media_plugin.cpp PROPERTIES
                            COMPILE_DEFINITIONS "TFWARP_MEDIA_PLUGIN_DIR=\"${CMAKE_BINARY_DIR}\";TFWARP_MEDIA_PLUGIN_INSTALL_DIR=\"${CMAKE_INSTALL_LIBDIR}/tfwarp\"")

# The media code as objects (the tests link them directly) and as the plugin.
add_library(av_media OBJECT ${AV_MEDIA_SOURCES} ${AV_DRAW_SOURCES})
set_target_properties(av_media PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(av_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(av_media PUBLIC av libwarp PkgConfig::FFMPEG PkgConfig::CAIRO Threads::Threads)
# The skeleton renderer computes its camera with Eigen (the engine keeps Eigen to itself).
target_link_libraries(av_media PRIVATE Eigen3::Eigen)
add_library(tfwarp_media MODULE src/media/media_plugin_entry.cpp)
set_target_properties(tfwarp_media PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(tfwarp_media PRIVATE av_media av libwarp PkgConfig::FFMPEG PkgConfig::CAIRO
                                           Threads::Threads)
