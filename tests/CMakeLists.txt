find_package(Catch2 2 REQUIRED)
include(Catch)

# One test binary; every tests/test_*.cpp is one unit under test.
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(tfwarp_tests catch_main.cpp ${TEST_SOURCES})
target_include_directories(tfwarp_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                        ${CMAKE_SOURCE_DIR}/libwarp/src ${CMAKE_SOURCE_DIR}/av/src)
# Eigen: the tests of the engine's private motion headers (rotations, kinematics, IK).
target_link_libraries(tfwarp_tests PRIVATE av_media av libwarp Catch2::Catch2 nlohmann_json::nlohmann_json
                                           Eigen3::Eigen PkgConfig::FFMPEG PkgConfig::CAIRO)
target_compile_definitions(tfwarp_tests PRIVATE
  TFWARP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TFWARP_BINARY="$<TARGET_FILE:tfwarp>")
add_dependencies(tfwarp_tests tfwarp tfwarp_media)
# The tools are tested through the binary, except the progress bar, which needs a terminal the
# binary cannot be given here: its one dependency-free source is built into the tests.
target_sources(tfwarp_tests PRIVATE ${CMAKE_SOURCE_DIR}/tools/progress_bar.cpp)
target_include_directories(tfwarp_tests PRIVATE ${CMAKE_SOURCE_DIR}/tools)
# A test whose data is missing (tests/shared_data.hpp) ends with exit code 4: skipped, not passed.
catch_discover_tests(tfwarp_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                     PROPERTIES SKIP_RETURN_CODE 4 ENVIRONMENT TFWARP_SKIP_EXIT_CODE=4)

# The public interface through libtfwarp.so alone, in a binary of its own: one that also linked
# the engine statically would hold two copies of its globals.
add_executable(tfwarp_public_api_tests catch_main.cpp public_api/test_public_api.cpp)
target_include_directories(tfwarp_public_api_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tfwarp_public_api_tests PRIVATE tfwarp_library Catch2::Catch2)
catch_discover_tests(tfwarp_public_api_tests TEST_PREFIX "api/")

# libtfwarp.so exports the tfwarp namespace only; its headers include nobody else's (see the script).
add_test(NAME library_exports_only_tfwarp
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/library_exports_only_tfwarp.sh $<TARGET_FILE:tfwarp_library>
                 ${PROJECT_SOURCE_DIR}/include/tfwarp)
# The AVX2 onset path exports no AVX code (see the script). GCC on x86-64 only: elsewhere the
# file compiles to a stub.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_test(NAME avx2_code_is_local
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/avx2_code_is_local.sh "$<TARGET_OBJECTS:libwarp>"
           COMMAND_EXPAND_LISTS)
endif()
