cubeswarm_test(test_gnn
  SOURCES test_offset_orbits.cpp test_model_config.cpp test_graph_batch.cpp test_gather_sum.cpp
          test_policy_net.cpp test_orthogonal_init.cpp test_dense_reference.cpp test_masked_categorical.cpp
          test_equivariance.cpp test_model_io.cpp test_local_inference.cpp test_policy_ensemble.cpp test_mirror.cpp test_lattice3d.cpp test_blas_check.cpp
  LIBS cubeswarm_gnn cubeswarm_env)
# LibTorch headers dominate the build time; parse them once for all test files.
target_precompile_headers(test_gnn PRIVATE <torch/torch.h> <gtest/gtest.h>)
