# Masked PPO (issue 4): rollout storage, GAE, the training loop, checkpoints, metrics.csv (the training
# curve is drawn from it by scripts/plot_figures.py), and the evaluation protocol of SPEC §7. The study (sweeps, figures) is lib/study, above it.
add_library(cubeswarm_ppo
  config.cpp
  gae.cpp
  rollout_buffer.cpp
  flops.cpp
  metrics.cpp
  checkpoint.cpp
  rollout.cpp
  reversals.cpp
  success_replay.cpp
  start_curriculum.cpp
  weights.cpp
  trainer.cpp
  evaluate.cpp
  trained_policy.cpp
  communicator.cpp
  gloo_communicator.cpp
)
target_include_directories(cubeswarm_ppo PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_ppo PUBLIC cubeswarm_env cubeswarm_gnn nlohmann_json::nlohmann_json)
# Data-parallel training (issue 14): c10d's ProcessGroupGloo is in Debian's libtorch_cpu (TorchConfig
# defines USE_C10D_GLOO); its header includes Gloo's (libgloo-dev).
find_path(GLOO_INCLUDE_DIR gloo/context.h REQUIRED)
target_include_directories(cubeswarm_ppo PRIVATE ${GLOO_INCLUDE_DIR})
target_precompile_headers(cubeswarm_ppo PRIVATE <torch/torch.h>)
