# Graph-native policy networks (issue 3): message passing over stencil offsets, dense reference, I/O.
add_library(cubeswarm_gnn
  offset_orbits.cpp
  model_config.cpp
  graph_batch.cpp
  gather_sum.cpp
  stencil_conv.cpp
  policy_net.cpp
  orthogonal_init.cpp
  dense_reference.cpp
  masked_categorical.cpp
  equivariance.cpp
  model_io.cpp
  model_files.cpp
  local_inference.cpp
  policy_ensemble.cpp
  mirror.cpp
  blas_check.cpp
)
target_include_directories(cubeswarm_gnn PUBLIC ${CMAKE_SOURCE_DIR}/lib)
target_link_libraries(cubeswarm_gnn PUBLIC cubeswarm_graph nlohmann_json::nlohmann_json ${TORCH_LIBRARIES})
# LibTorch headers dominate the build time; parse them once.
target_precompile_headers(cubeswarm_gnn PRIVATE <torch/torch.h>)
