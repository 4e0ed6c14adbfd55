cubeswarm_test(test_gnn
  SOURCES test_policy_net.cpp test_dense_reference.cpp
  LIBS cubeswarm_gnn)
target_precompile_headers(test_gnn PRIVATE <torch/torch.h> <gtest/gtest.h>)
