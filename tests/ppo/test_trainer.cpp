#include "ppo/trainer.hpp"

#include <filesystem>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gnn/model_io.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/metrics.hpp"

namespace cubeswarm::ppo {
namespace {
namespace fs = std::filesystem;

TrainConfig tiny_config() {
  TrainConfig c;
  c.target = "line";
  c.model = {"cnn", 3, {1, 8, 16, 8}, "exact"};
  c.n_steps = 64;
  c.batch_size = 16;
  c.n_epochs = 2;
  c.episode_steps = 30;
  c.num_envs = 2;
  c.total_steps = 4 * 64 * 2;  // four updates
  c.checkpoint_every = 2;
  c.threads = 1;
  c.seed = 3;
  return c;
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cubeswarm_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir.string();
}

std::vector<torch::Tensor> parameters_of(const std::string& dir) {
  std::vector<torch::Tensor> out;
  for (const auto& p : gnn::load_model(trained_model_dir(dir))->parameters()) out.push_back(p.detach().clone());
  return out;
}

void expect_same_parameters(const std::string& a, const std::string& b) {
  const auto pa = parameters_of(a), pb = parameters_of(b);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "parameter " << i;
}

TEST(Train, FirstMinibatchRatioIsOneAndStatisticsAreLogged) {
  const std::string dir = fresh_dir("ratio");
  TrainOptions options{dir, false, false, {}};
  const TrainSummary summary = train(tiny_config(), options);
  ASSERT_EQ(summary.log.size(), 4u);
  for (const UpdateLog& row : summary.log) {
    // Parameters are unchanged since the rollout: the ratio of the first minibatch is 1 up to float
    // rounding (the rollout evaluated one ensemble at a time, the minibatch sixteen at once).
    EXPECT_LT(row.first_ratio_error, 1e-6);
    EXPECT_GE(row.clip_fraction, 0);
    EXPECT_GE(row.approx_kl, -1e-7);
    EXPECT_TRUE(std::isfinite(row.value_loss));
    EXPECT_GT(row.flops, 0);
  }
  EXPECT_EQ(summary.log.back().steps, 4 * 64 * 2);
  for (const char* file : {"config.json", "metrics.csv", "curve.svg", "model/model.pt", "model/model.json"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / file)) << file;
  EXPECT_EQ(read_metrics_csv(dir + "/metrics.csv", 1000).size(), 4u);
  fs::remove_all(dir);
}

TEST(Train, SameSeedSameResult) {
  const std::string a = fresh_dir("seed_a"), b = fresh_dir("seed_b");
  const TrainSummary sa = train(tiny_config(), {a, false, false, {}});
  const TrainSummary sb = train(tiny_config(), {b, false, false, {}});
  for (std::size_t i = 0; i < sa.log.size(); ++i) {
    EXPECT_EQ(sa.log[i].policy_loss, sb.log[i].policy_loss);
    EXPECT_EQ(sa.log[i].value_loss, sb.log[i].value_loss);
    EXPECT_EQ(sa.log[i].episode_return, sb.log[i].episode_return);
  }
  expect_same_parameters(a, b);
  TrainConfig other = tiny_config();
  other.seed = 4;
  const std::string c = fresh_dir("seed_c");
  const TrainSummary sc = train(other, {c, false, false, {}});
  EXPECT_NE(sa.log.back().policy_loss, sc.log.back().policy_loss);
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(Train, ResumeFromCheckpointContinuesExactly) {
  const std::string straight = fresh_dir("straight"), interrupted = fresh_dir("interrupted");
  const TrainSummary full = train(tiny_config(), {straight, false, false, {}});
  // Stop after update 3: the last checkpoint is update 2, so update 3 is redone after resuming.
  TrainOptions crash{interrupted, false, false, [](const UpdateLog& row) {
                       if (row.update == 3) throw std::runtime_error("simulated crash");
                     }};
  EXPECT_THROW(train(tiny_config(), crash), std::runtime_error);
  const TrainSummary resumed = train(tiny_config(), {interrupted, true, false, {}});
  ASSERT_EQ(resumed.log.size(), full.log.size());
  for (std::size_t i = 0; i < full.log.size(); ++i) {
    EXPECT_EQ(resumed.log[i].update, full.log[i].update);
    EXPECT_FLOAT_EQ(float(resumed.log[i].policy_loss), float(full.log[i].policy_loss)) << "update " << i + 1;
    EXPECT_FLOAT_EQ(float(resumed.log[i].value_loss), float(full.log[i].value_loss)) << "update " << i + 1;
  }
  expect_same_parameters(straight, interrupted);
  for (const auto& d : {straight, interrupted}) fs::remove_all(d);
}

TEST(Train, CurriculumRaisesThePerturbationWithSuccessThenSwitchesToRandomStarts) {
  TrainConfig c = tiny_config();
  c.curriculum = true;
  c.curriculum_start = 1;
  c.curriculum_max = 2;
  c.curriculum_success = 0.3;
  c.total_steps = 6 * 64 * 2;
  std::vector<int> moves;
  std::vector<double> success;
  const std::string dir = fresh_dir("curriculum");
  train(c, {dir, false, false, [&](const UpdateLog& row) {
              moves.push_back(row.curriculum_moves);
              success.push_back(row.success_rate);
            }});
  ASSERT_EQ(moves.size(), 6u);
  EXPECT_EQ(moves[0], 1);
  for (std::size_t i = 1; i < moves.size(); ++i) {
    // Doubles after an update at or above the threshold, past curriculum_max random growth (0).
    const int expected = success[i - 1] >= c.curriculum_success && moves[i - 1] > 0
                             ? (moves[i - 1] * 2 > c.curriculum_max ? 0 : moves[i - 1] * 2)
                             : moves[i - 1];
    EXPECT_EQ(moves[i], expected) << "update " << i + 1;
  }
  EXPECT_EQ(moves.back(), 0) << "the curriculum never reached random starts";
  fs::remove_all(dir);
}

TEST(Train, ResumeWithoutCheckpointSaysSo) {
  const std::string dir = fresh_dir("nockpt");
  EXPECT_THROW(train(tiny_config(), {dir, true, false, {}}), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cubeswarm::ppo
