cmake_minimum_required(VERSION 3.25)
project(utm_sim VERSION 0.1.0 LANGUAGES CXX)

# UTM corridor simulator: one build, one library per top-level folder.
# Dependency order (one way): utm <- scenarios <- policy <- training, xai <- tools.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UTM_NATIVE "Compile with -march=native (binaries become machine-specific)" OFF)
option(UTM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(UTM_BUILD_TESTS "Build unit/integration tests" ON)
option(UTM_BUILD_BENCHMARKS "Build the Google Benchmark programs (with the tests)" ON)
option(UTM_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only; docs/fuzzing.md)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports false -Wrestrict positives inside std::string at -O2 (GCC PR 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(UTM_NATIVE)
  add_compile_options(-march=native)
endif()
if(UTM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(UTM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UTM_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  if(UTM_SANITIZE)
    message(FATAL_ERROR "UTM_BUILD_FUZZERS sets its own sanitizers; leave UTM_SANITIZE off")
  endif()
  # Every library is instrumented for coverage and the sanitizers; only the fuzz targets link
  # libFuzzer's main (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt). UB aborts, as under ASan.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Python module utmsim (tools/python, docs/python.md): on where pybind11, the Python 3 headers
# and NumPy are found; off under the sanitizers (an ASan extension only loads with LD_PRELOAD).
# Debian's interpreter is preferred: its python3-numpy / python3-pytest serve it.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter of utmsim")
endif()
set(utm_python_default OFF)
if(NOT UTM_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(utm_python_default ON)
  endif()
endif()
option(UTM_BUILD_PYTHON "Build the Python module utmsim (needs pybind11, Python 3 dev, NumPy)"
       ${utm_python_default})
if(UTM_BUILD_PYTHON)
  if(UTM_SANITIZE)
    message(FATAL_ERROR "UTM_BUILD_PYTHON does not work with UTM_SANITIZE")
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  find_package(pybind11 CONFIG REQUIRED)
  # The libraries are linked into the extension module, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Library helper: every .cc in the folder is a source of the library.
function(utm_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
  add_library(${name} STATIC ${srcs} ${PROJECT_SOURCE_DIR}/utm/geometry.h)
  set_target_properties(${name} PROPERTIES LINKER_LANGUAGE CXX)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}>)
endfunction()

add_subdirectory(utm)
add_subdirectory(scenarios)
add_subdirectory(policy)
add_subdirectory(training)
add_subdirectory(xai)
add_subdirectory(tools)

if(UTM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(UTM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# Install rules, the exported CMake package and their acceptance test (cmake/UtmInstall.cmake).
include(cmake/UtmInstall.cmake)
