# The decentralised runtime (issue 12). No LibTorch anywhere here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# What one cube runs: its weights and its program (Eigen; env's move rules for its own legality check).
add_library(cubeswarm_controller
  controller_weights.cpp
  cube_controller.cpp
)
target_include_directories(cubeswarm_controller PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_controller PUBLIC cubeswarm_env Eigen3::Eigen)

# The simulator side: weights from the dense export, links between cubes, rounds, episodes.
add_library(cubeswarm_swarm
  dense_import.cpp
  links.cpp
  sync_swarm.cpp
  swarm_episodes.cpp
  path_comparison.cpp
  async_swarm.cpp
)
target_link_libraries(cubeswarm_swarm PUBLIC cubeswarm_controller nlohmann_json::nlohmann_json)
