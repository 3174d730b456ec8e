# libwarp: the engine. Pure C++17; no file formats, no printing. KissFFT's header-only C++
# template (kissfft.hh) is used in double precision (the cycle detector, the DCT-IV) and on
# float lanes (the onset detector's STFT, eight lanes in onset_spectrum_avx2.cpp where the
# processor has AVX2); its C complex transform takes the onset frames of odd length.
# One source list per part; include/warp/ is what av/ and tools/ include, src/<part>/*.hpp
# is private to the engine.
set(WARP_CORE_SOURCES
  src/core/bell.cpp
  src/core/channel_mix.cpp
  src/core/column_envelope.cpp
  src/core/cycle.cpp
  src/core/dct4.cpp
  src/core/lct.cpp
  src/core/partition.cpp
  src/core/plan.cpp
  src/core/planner.cpp
  src/core/stretch_limits.cpp
  src/core/stretch_target.cpp
  src/core/tf_raster.cpp
  src/core/thread_pool.cpp
  src/core/time_map.cpp
  src/core/track.cpp
  src/core/warp.cpp)
set(WARP_AUDIO_SOURCES
  src/audio/audio_analysis.cpp
  src/audio/audio_cycle.cpp
  src/audio/audio_source.cpp
  src/audio/audio_stretcher.cpp
  src/audio/audio_tf_image.cpp
  src/audio/onset.cpp
  src/audio/onset_spectrum_avx2.cpp
  src/audio/varispeed.cpp)
set(WARP_MOTION_SOURCES
  src/motion/foot_lock.cpp
  src/motion/footfall_sync.cpp
  src/motion/footfalls.cpp
  src/motion/forward_kinematics.cpp
  src/motion/gait_cycles.cpp
  src/motion/heading.cpp
  src/motion/join_overshoot.cpp
  src/motion/joint_groups.cpp
  src/motion/joint_rates.cpp
  src/motion/kept_turn.cpp
  src/motion/leg_ik.cpp
  src/motion/motion_curves.cpp
  src/motion/motion_partition.cpp
  src/motion/motion_stretcher.cpp
  src/motion/motion_warp.cpp
  src/motion/rotation.cpp
  src/motion/stance_feet.cpp
  src/motion/steadiest_run.cpp)
set(WARP_SYNC_SOURCES
  src/sync/align_quality.cpp
  src/sync/beat_map.cpp
  src/sync/beats.cpp
  src/sync/dtw.cpp
  src/sync/features.cpp
  src/sync/markers.cpp)

add_library(libwarp STATIC ${WARP_CORE_SOURCES} ${WARP_AUDIO_SOURCES} ${WARP_MOTION_SOURCES}
                           ${WARP_SYNC_SOURCES})
# PIC: the media plugin links libwarp and the av core too. No semantic interposition, so the
# engine's calls inline and bind as they do in a PIE executable.
set_target_properties(libwarp PROPERTIES OUTPUT_NAME warp POSITION_INDEPENDENT_CODE ON)
target_compile_options(libwarp PRIVATE -fno-semantic-interposition)
target_include_directories(libwarp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(libwarp SYSTEM PRIVATE ${KISSFFT_INCLUDE_DIRS})
target_link_libraries(libwarp PUBLIC Threads::Threads PRIVATE Eigen3::Eigen PkgConfig::KISSFFT)
# KissFFT's butterflies multiply std::complex values; without this GCC follows every product
# with a NaN/infinity recovery test (C99 Annex G). Products of finite numbers are unchanged.
set_source_files_properties(src/core/dct4.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-fcx-limited-range>)
# The rotation kernels (src/motion/trig_kernels.hpp) vectorise only when sqrt need not set
# errno and a select may compute both of its sides; neither changes a result.
set_source_files_properties(src/motion/rotation.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
