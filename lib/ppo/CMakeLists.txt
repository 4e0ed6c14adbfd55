# Masked PPO (issue 4): rollout storage, GAE, the training loop, checkpoints, metrics and plots,
# and the evaluation protocol of SPEC §7.
add_library(cubeswarm_ppo
  config.cpp
  gae.cpp
  rollout_buffer.cpp
  flops.cpp
  plot.cpp
  metrics.cpp
  checkpoint.cpp
  rollout.cpp
  reversals.cpp
  start_curriculum.cpp
  trainer.cpp
  evaluate.cpp
  trained_policy.cpp
  sweep.cpp
  morph.cpp
  study_figures.cpp
)
target_include_directories(cubeswarm_ppo PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_ppo PUBLIC cubeswarm_env cubeswarm_gnn nlohmann_json::nlohmann_json)
target_precompile_headers(cubeswarm_ppo PRIVATE <torch/torch.h>)
