# The onboard example, built against an installed lfr the way a vehicle module builds:
#   cmake -S examples/onboard -B build-example -DCMAKE_PREFIX_PATH=<lfr's install prefix>
#   cmake --build build-example
# (CI builds it so in the release and aarch64 presets: tests/consumer.)
cmake_minimum_required(VERSION 3.20)
project(lfr_onboard_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(lfr 0.1 CONFIG REQUIRED)
add_executable(lfr_onboard_example onboard.cpp)
target_link_libraries(lfr_onboard_example PRIVATE lfr::recog)
