# The swarm's tests build models through gnn's torch-free facade (create_model, PolicyEvaluator), so
# none of these files parses LibTorch headers.
cubeswarm_test(test_swarm
  SOURCES test_controller_weights.cpp test_cube_controller.cpp test_sync_swarm.cpp test_swarm_episodes.cpp
  LIBS cubeswarm_swarm cubeswarm_gnn)
