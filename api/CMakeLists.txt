# api: the installed public interface (include/tfwarp/) over the engine's front ends, built as
# libtfwarp.so. The engine and the formats are linked in statically and kept local by the
# version script: only the tfwarp namespace is exported, so the engine stays free to change.
set(API_SOURCES
  align.cpp
  audio_file.cpp
  audio_stretch.cpp
  cycle.cpp
  error.cpp
  motion.cpp
  motion_stretch.cpp
  stream_stretcher.cpp
  time_map.cpp)

configure_file(${PROJECT_SOURCE_DIR}/include/tfwarp/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/tfwarp/version.hpp @ONLY)

add_library(tfwarp_library SHARED ${API_SOURCES})
add_library(tfwarp::tfwarp ALIAS tfwarp_library)
set_target_properties(tfwarp_library PROPERTIES
  OUTPUT_NAME tfwarp
  EXPORT_NAME tfwarp
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
target_include_directories(tfwarp_library
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tfwarp_library PRIVATE av libwarp Threads::Threads)
target_link_options(tfwarp_library PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
# Every symbol resolved at link time, except under the sanitizers, whose runtime may come from
# the executable.
if(NOT TFWARP_SANITIZE AND NOT TFWARP_TSAN)
  target_link_options(tfwarp_library PRIVATE -Wl,--no-undefined)
endif()
