// A tiny end-to-end run: PPO must learn to fold four cubes into a 2×2 square from every tetromino,
// greedily and near the optimum, and far more directly than the same network untrained.
#include <filesystem>

#include <gtest/gtest.h>

#include "env/target.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/trained_policy.hpp"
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
  config.model = {"cnn", 3, {1, 32, 64, 16}, "exact"};
  config.episode_steps = 40;
  config.total_steps = 12288;  // two updates of 4 environments × 2048 steps
  config.num_envs = 4;
  config.n_steps = 2048;
  config.threads = 2;
  config.seed = 1;
  config.checkpoint_every = 0;
  train(config, {(dir / "run").string(), false, false, {}});

  const env::Target target = env::resolve_target(target_file);
  EvalConfig eval;
  eval.episodes = 200;
  eval.max_steps = config.episode_steps;
  eval.radius = -1;
  const TrainedPolicy trained((dir / "run").string());
  const EvalSummary greedy = trained.evaluate(eval);
  eval.mode = ActionMode::kSample;
  const EvalSummary sampled = trained.evaluate(eval);
  gnn::PolicyNet fresh(config.model);
  gnn::orthogonal_init(*fresh, config.seed);
  const EvalSummary untrained = evaluate(*fresh, target, eval);
  std::printf("square: trained greedy %.2f success at %.2f x optimum; sampling %.2f x optimum, untrained %.2f x\n",
              greedy.success_rate, greedy.optimal_ratio, sampled.optimal_ratio, untrained.optimal_ratio);
  EXPECT_GE(greedy.success_rate, 0.95);
  EXPECT_LT(greedy.optimal_ratio, 1.2);
  // Random tetrominoes fold into the square by chance too; training must make it much more direct.
  EXPECT_LT(sampled.optimal_ratio * 1.5, untrained.optimal_ratio);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cubeswarm::ppo
