# tools: the tfwarp command line, one file per subcommand plus what they share.
set(TOOL_SOURCES
  align.cpp
  align_segments.cpp
  audio_file_warp.cpp
  audio_ratio_range.cpp
  batch.cpp
  command_table.cpp
  cycle.cpp
  film_audio.cpp
  film_dub.cpp
  film_info.cpp
  film_options.cpp
  film_retime.cpp
  heap_reserve.cpp
  info.cpp
  loop.cpp
  main.cpp
  mono_excerpt.cpp
  motion_commands.cpp
  motion_input.cpp
  motion_retime.cpp
  option_checks.cpp
  plot.cpp
  plot_audio.cpp
  plot_panels.cpp
  plot_stream.cpp
  preview.cpp
  preview_audio.cpp
  progress_bar.cpp
  report_json.cpp
  stage_progress.cpp
  stream_kind.cpp
  stretch.cpp
  stretch_target.cpp
  suggest.cpp
  sync.cpp
  sync_audio_input.cpp
  sync_beats.cpp
  sync_reference.cpp
  verbosity.cpp
  worker_threads.cpp)
add_executable(tfwarp ${TOOL_SOURCES})
set_target_properties(tfwarp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(tfwarp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tfwarp PRIVATE av libwarp CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(tfwarp PRIVATE TFWARP_VERSION="${PROJECT_VERSION}")
add_dependencies(tfwarp tfwarp_media)  # loaded at run time from tfwarp's folder
