cubeswarm_test(test_ppo
  SOURCES test_gae.cpp test_config.cpp test_start_curriculum.cpp test_rollout.cpp test_reversals.cpp test_success_replay.cpp test_weights.cpp test_trainer.cpp test_data_parallel.cpp test_evaluate.cpp
  LIBS cubeswarm_ppo)
target_precompile_headers(test_ppo PRIVATE <torch/torch.h>)
cubeswarm_test(test_ppo_slow SLOW
  SOURCES test_training_succeeds.cpp
  LIBS cubeswarm_ppo)
target_precompile_headers(test_ppo_slow REUSE_FROM test_ppo)
