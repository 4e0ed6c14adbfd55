# Command-line helpers shared by all subcommands (argument parsing, JSON-lines driver, atomic files).
add_library(cubeswarm_cli cubeswarm/cli.cpp)
target_include_directories(cubeswarm_cli PUBLIC ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_cli PUBLIC cubeswarm_graph nlohmann_json::nlohmann_json)

# Each cmd_*.cpp registers one subcommand with the dispatcher in main.cpp.
file(GLOB CUBESWARM_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cubeswarm/cmd_*.cpp)
add_executable(cubeswarm cubeswarm/main.cpp cubeswarm/local_ranks.cpp cubeswarm/plot_script.cpp ${CUBESWARM_COMMANDS})
target_link_libraries(cubeswarm PRIVATE cubeswarm_cli cubeswarm_env cubeswarm_gnn cubeswarm_ppo cubeswarm_study cubeswarm_swarm)
# `figures` draws its line charts with scripts/plot_figures.py (cubeswarm/plot_script.hpp).
set_source_files_properties(cubeswarm/plot_script.cpp PROPERTIES COMPILE_DEFINITIONS
  "CUBESWARM_PYTHON=\"${CUBESWARM_PYTHON}\";CUBESWARM_PLOT_SCRIPT=\"${CMAKE_SOURCE_DIR}/scripts/plot_figures.py\"")

# One cube's program, linked statically and without LibTorch: its size is the onboard footprint.
add_executable(cube_controller controller/main.cpp)
target_link_libraries(cube_controller PRIVATE cubeswarm_swarm cubeswarm_cli)
# The sanitizer runtimes cannot be linked into a static executable.
if(NOT CUBESWARM_SANITIZE AND NOT CUBESWARM_FUZZ)
  target_link_options(cube_controller PRIVATE -static)
endif()
