# Built against an installed tfwarp only: cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.18)
project(stretch_buffer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(tfwarp CONFIG REQUIRED)
add_executable(stretch_buffer main.cpp)
target_link_libraries(stretch_buffer PRIVATE tfwarp::tfwarp)
