// A tiny end-to-end run: PPO must learn to fold four cubes into a 2×2 square from every tetromino,
// clearly better than the same network untrained.
#include <filesystem>

#include <gtest/gtest.h>

#include "env/target.hpp"
#include "gnn/orthogonal_init.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/evaluate.hpp"
#include "ppo/trainer.hpp"
#include "graph/file_io.hpp"

namespace cubeswarm::ppo {
namespace {
namespace fs = std::filesystem;

TEST(TinyTraining, LearnsTheSquareReliably) {
  const fs::path dir = fs::temp_directory_path() / ("cubeswarm_tiny_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string target_file = (dir / "square.txt").string();
  write_file_atomically(target_file, "##\n##\n");

  TrainConfig config;
  config.target = target_file;
  config.model = {"cnn", 3, {1, 16, 32, 16}, "exact"};
  config.episode_steps = 40;
  config.total_steps = 12288;
  config.n_steps = 512;
  config.num_envs = 4;
  config.threads = 2;
  config.seed = 1;
  config.checkpoint_every = 0;
  train(config, {(dir / "run").string(), false, false, {}});

  const env::Target target = env::resolve_target(target_file);
  EvalConfig eval;
  eval.episodes = 200;
  eval.max_steps = config.episode_steps;
  eval.radius = -1;
  TrainedModel trained = load_trained_model((dir / "run").string());
  const EvalSummary after = evaluate(*trained.net, target, eval);
  gnn::PolicyNet fresh(config.model);
  gnn::orthogonal_init(*fresh, config.seed);
  const EvalSummary before = evaluate(*fresh, target, eval);
  std::printf("square: untrained %.2f success, trained %.2f success at %.2f x optimum\n", before.success_rate,
              after.success_rate, after.optimal_ratio);
  EXPECT_GE(after.success_rate, 0.95);
  EXPECT_GT(after.success_rate, before.success_rate + 0.2);
  EXPECT_LT(after.optimal_ratio, 2.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cubeswarm::ppo
