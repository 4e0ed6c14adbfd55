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

find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Torch REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Data shipped with the project (built-in target shapes, configs) is located relative to the source tree.
add_compile_definitions(CUBESWARM_DATA_DIR="${CMAKE_SOURCE_DIR}/data")

add_subdirectory(lib/graph)
add_subdirectory(lib/env)
add_subdirectory(lib/gnn)
add_subdirectory(lib/ppo)
add_subdirectory(lib/swarm)
add_subdirectory(tools)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)
