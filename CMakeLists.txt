cmake_minimum_required(VERSION 3.18)
project(cubeswarm VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

# Reliability builds (docs/reliability.md "Fuzzing and sanitizers").
# CUBESWARM_SANITIZE: everything under AddressSanitizer and UndefinedBehaviorSanitizer (gcc or clang);
# any undefined behaviour aborts, so a report fails the test that caused it.
# CUBESWARM_FUZZ: clang only; the libraries get libFuzzer's coverage instrumentation as well and
# tests/fuzz builds the fuzz_<harness> binaries.
option(CUBESWARM_SANITIZE "build with -fsanitize=address,undefined" OFF)
option(CUBESWARM_FUZZ "build the libFuzzer harnesses (clang)" OFF)
if(CUBESWARM_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CUBESWARM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
if(CUBESWARM_SANITIZE OR CUBESWARM_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CUBESWARM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Torch REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# The line charts: scripts/plot_figures.py run by a Python with matplotlib (Debian's python3-matplotlib,
# installed by scripts/setup, is for /usr/bin/python3).
set(CUBESWARM_PYTHON /usr/bin/python3 CACHE FILEPATH "the Python with matplotlib that runs scripts/plot_figures.py")


add_subdirectory(lib/graph)
add_subdirectory(lib/env)
add_subdirectory(lib/gnn)
add_subdirectory(lib/ppo)
add_subdirectory(lib/study)
add_subdirectory(lib/swarm)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)
