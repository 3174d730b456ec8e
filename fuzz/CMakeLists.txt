# libFuzzer targets: configure with CC=clang CXX=clang++ -DTFWARP_FUZZ=ON -DTFWARP_TESTS=OFF.
# Every library is built with the fuzzer's coverage instrumentation and ASan/UBSan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TFWARP_FUZZ needs clang (CXX=clang++)")
endif()
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/libwarp/src)  # engine internals
  target_link_libraries(${name} PRIVATE av libwarp)
endforeach()
