# The environments of the swarm models (pivot2d, slide2d): move rules, overlap, targets, initial configurations, episodes,
# batched environments, the optimal solver and SVG rendering. No torch here.
add_library(cubeswarm_env
  moves.cpp
  swarm_model.cpp
  slide2d.cpp
  pivot3d.cpp
  overlap.cpp
  target.cpp
  initial.cpp
  reward.cpp
  environment.cpp
  start_distribution.cpp
  visited_configurations.cpp
  vec_env.cpp
  solver.cpp
  assignment.cpp
  lower_bound.cpp
  planner.cpp
  svg.cpp
  render.cpp
)
target_include_directories(cubeswarm_env PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_env PUBLIC cubeswarm_graph PRIVATE nlohmann_json::nlohmann_json)
