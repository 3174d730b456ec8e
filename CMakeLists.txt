cmake_minimum_required(VERSION 3.18)
project(tfwarp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(TFWARP_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(TFWARP_TSAN "Build with -fsanitize=thread (not with TFWARP_SANITIZE)" OFF)
option(TFWARP_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(TFWARP_TESTS "Build the test suite" ON)

# Several build trees of one checkout share compiled objects through ccache when it is there.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(TFWARP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TFWARP_TSAN)
  if(TFWARP_SANITIZE)
    message(FATAL_ERROR "TFWARP_TSAN and TFWARP_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(KISSFFT REQUIRED IMPORTED_TARGET kissfft-float)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswresample libswscale)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-png)
find_package(Eigen3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# libwarp: the engine. Pure C++17; KissFFT's header-only C++ template (kissfft.hh) is used in
# double precision (the cycle detector, the DCT-IV) and on float lanes (the onset detector's
# STFT, eight lanes in onset_spectrum_avx2.cpp where the processor has AVX2); its C complex
# transform takes the onset frames of odd length.
file(GLOB LIBWARP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libwarp/src/*.cpp)
add_library(libwarp STATIC ${LIBWARP_SOURCES})
# PIC: the media plugin links libwarp and the av core too. No semantic interposition, so the
# engine's calls inline and bind as they do in a PIE executable.
set_target_properties(libwarp PROPERTIES OUTPUT_NAME warp POSITION_INDEPENDENT_CODE ON)
target_compile_options(libwarp PRIVATE -fno-semantic-interposition)
target_include_directories(libwarp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/libwarp/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/libwarp/src)
target_include_directories(libwarp SYSTEM PRIVATE ${KISSFFT_INCLUDE_DIRS})
target_link_libraries(libwarp PUBLIC Eigen3::Eigen PRIVATE PkgConfig::KISSFFT)
# KissFFT's butterflies multiply std::complex values; without this GCC follows every product
# with a NaN/infinity recovery test (C99 Annex G). Products of finite numbers are unchanged.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/libwarp/src/dct4.cpp PROPERTIES
                            COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-fcx-limited-range>)
# The rotation kernels (libwarp/src/trig_kernels.hpp) vectorise only when sqrt need not set
# errno and a select may compute both of its sides; neither changes a result.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/libwarp/src/rotation.cpp PROPERTIES
                            COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")

# av: file formats and media. The core (libsndfile, BVH/CSV text) is linked into tfwarp; the
# parts that need FFmpeg or cairo (decoding containers, MP4 writing, preview frames, plots) are
# the media plugin libtfwarp_media.so, which tfwarp dlopen()s on first use (av/media_plugin.hpp):
# loading FFmpeg and cairo's 136 libraries costs every run ~30 ms of CPU.
file(GLOB AV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/av/src/*.cpp)
set(AV_MEDIA_SOURCES)
foreach(name media_audio mp4_writer preview plot canvas skeleton_renderer)
  list(APPEND AV_MEDIA_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/av/src/${name}.cpp)
endforeach()
list(REMOVE_ITEM AV_SOURCES ${AV_MEDIA_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/av/src/media_plugin_entry.cpp)
add_library(av STATIC ${AV_SOURCES})
set_target_properties(av PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(av PRIVATE -fno-semantic-interposition)
target_include_directories(av PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/av/include
                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/av/src)
target_link_libraries(av PUBLIC libwarp nlohmann_json::nlohmann_json
                         PRIVATE PkgConfig::SNDFILE Threads::Threads ${CMAKE_DL_LIBS})
# The loader looks next to the running executable first, then here (tests, fuzz targets).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/av/src/media_plugin.cpp PROPERTIES
                            COMPILE_DEFINITIONS "TFWARP_MEDIA_PLUGIN_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\"")

# The media code as objects (the tests link them directly) and as the plugin.
add_library(av_media OBJECT ${AV_MEDIA_SOURCES})
set_target_properties(av_media PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(av_media PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/av/src)
target_link_libraries(av_media PUBLIC av libwarp PkgConfig::FFMPEG PkgConfig::CAIRO Threads::Threads)
add_library(tfwarp_media MODULE ${CMAKE_CURRENT_SOURCE_DIR}/av/src/media_plugin_entry.cpp)
target_link_libraries(tfwarp_media PRIVATE av_media av libwarp PkgConfig::FFMPEG PkgConfig::CAIRO Threads::Threads)

# tools: the tfwarp command line, one file per subcommand.
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
add_executable(tfwarp ${TOOL_SOURCES})
target_include_directories(tfwarp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_link_libraries(tfwarp PRIVATE av libwarp CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(tfwarp PRIVATE TFWARP_VERSION="${PROJECT_VERSION}")
add_dependencies(tfwarp tfwarp_media)  # loaded at run time from tfwarp's folder

if(TFWARP_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TFWARP_FUZZ)
  add_subdirectory(fuzz)
endif()
