cubeswarm_test(test_study
  SOURCES test_sweep.cpp test_study_figures.cpp
  LIBS cubeswarm_study)
target_precompile_headers(test_study PRIVATE <torch/torch.h>)
