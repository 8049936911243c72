# Programs built against the installed utm package (README "Install"):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix of `cmake --install`>
#   cmake --build build-examples
# tests/install/install_test.sh builds and runs them in the test suite.
cmake_minimum_required(VERSION 3.25)
project(utm_examples LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(utm 0.1 REQUIRED)

# One three-agent episode of a scenario file with the controllers it names.
add_executable(run_episode run_episode.cc)
target_link_libraries(run_episode PRIVATE utm::policy)

# One corridor fleet flown by Modified Voltage Potential conflict resolution.
add_executable(corridor_fleet corridor_fleet.cc)
target_link_libraries(corridor_fleet PRIVATE utm::policy)
