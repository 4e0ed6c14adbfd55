# The study above PPO (issue 13's layout): sweeps of training runs and their results table, morphing
# chains of trained models, and the tables and the morph drawn from the results (the line charts:
# scripts/plot_figures.py).
add_library(cubeswarm_study
  sweep.cpp
  morph.cpp
  study_figures.cpp
)
target_include_directories(cubeswarm_study PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_study PUBLIC cubeswarm_ppo)
target_precompile_headers(cubeswarm_study PRIVATE <torch/torch.h>)
