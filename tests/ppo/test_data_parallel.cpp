// Data-parallel PPO (issue 14): ranks on loopback (threads of this test, each a GlooCommunicator) train
// the model one process stepping the same environments trains.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <thread>
#include <tuple>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gnn/model_io.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/communicator.hpp"
#include "ppo/gloo_communicator.hpp"
#include "ppo/trainer.hpp"

namespace cubeswarm::ppo {
namespace {
namespace fs = std::filesystem;

// Three updates of a tiny net with everything on that the trainer reduces over the ranks: the
// curriculum (episode order), imitation, reversals, several minibatches and epochs.
TrainConfig small_config() {
  TrainConfig c;
  c.target = "line";
  c.model = {"cnn", 3, {1, 8, 16, 8}, "exact"};
  c.num_envs = 4;
  c.n_steps = 32;
  c.batch_size = 16;
  c.n_epochs = 2;
  c.episode_steps = 30;
  c.total_steps = 3 * 32 * 4;
  c.curriculum_max = 4;
  c.curriculum_window = 4;
  c.threads = 1;
  c.seed = 5;
  return c;
}

int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  EXPECT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length), 0);
  ::close(fd);
  return ntohs(address.sin_port);
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "cubeswarm_data_parallel_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(dir);
  return dir;
}

// Rank 0's summary of a run on `world_size` ranks (threads), each writing into its own directory so
// that a file written by a rank other than 0 would show.
std::vector<TrainSummary> train_on_ranks(const TrainConfig& config, const std::vector<std::string>& dirs) {
  const int world_size = int(dirs.size()), port = free_port();
  std::vector<TrainSummary> summaries(world_size);
  std::vector<std::string> errors(world_size);
  std::vector<std::thread> ranks;
  for (int r = 0; r < world_size; ++r)
    ranks.emplace_back([&, r] {
      try {
        GlooCommunicator communicator({r, world_size, "127.0.0.1", port, 60});
        TrainOptions options;
        options.out_dir = dirs[r];
        options.progress = false;
        options.ranks = &communicator;
        summaries[r] = train(config, options);
      } catch (const std::exception& e) {
        errors[r] = e.what();
      }
    });
  for (std::thread& t : ranks) t.join();
  for (int r = 0; r < world_size; ++r) EXPECT_EQ(errors[r], "") << "rank " << r;
  return summaries;
}

void expect_close(double a, double b, const char* what, int update) {
  if (std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a)) << what << " of update " << update;
    return;
  }
  EXPECT_NEAR(a, b, 1e-5 * (1 + std::abs(b))) << what << " of update " << update;
}

// Every metrics.csv column but the times: the rollouts' counts and everything computed from them alone
// exactly; the losses and the statistics of the update to float rounding (each minibatch's gradient is
// summed over the ranks' halves, not over the whole minibatch at once).
void expect_same_log(const std::vector<UpdateLog>& ranks, const std::vector<UpdateLog>& alone) {
  ASSERT_EQ(ranks.size(), alone.size());
  for (std::size_t u = 0; u < alone.size(); ++u) {
    const UpdateLog &a = ranks[u], &b = alone[u];
    const int update = b.update;
    EXPECT_EQ(a.update, b.update);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.episodes, b.episodes) << update;
    EXPECT_EQ(a.labelled_states, b.labelled_states);
    EXPECT_EQ(a.flops, b.flops) << update;
    EXPECT_EQ(a.minibatch_steps, b.minibatch_steps) << update;
    using Column = std::tuple<double, double, const char*>;
    for (const auto& [x, y, what] : std::initializer_list<Column>{{a.episode_return, b.episode_return, "episode_return"},
                              {a.episode_length, b.episode_length, "episode_length"},
                              {a.success_rate, b.success_rate, "success_rate"},
                              {a.start_random_share, b.start_random_share, "start_random_share"},
                              {a.random_growth_success, b.random_growth_success, "random_growth_success"},
                              {a.optimal_action_share, b.optimal_action_share, "optimal_action_share"},
                              {a.reversal_share, b.reversal_share, "reversal_share"},
                              {a.policy_loss, b.policy_loss, "policy_loss"},
                              {a.value_loss, b.value_loss, "value_loss"},
                              {a.entropy_loss, b.entropy_loss, "entropy_loss"},
                              {a.imitation_loss, b.imitation_loss, "imitation_loss"},
                              {a.reversal_loss, b.reversal_loss, "reversal_loss"},
                              {a.approx_kl, b.approx_kl, "approx_kl"},
                              {a.clip_fraction, b.clip_fraction, "clip_fraction"},
                              {a.first_ratio_error, b.first_ratio_error, "first_ratio_error"},
                              {a.explained_variance, b.explained_variance, "explained_variance"}})
      expect_close(x, y, what, update);
    for (int k = 0; k < kLoggedLevels; ++k) {
      expect_close(a.start_share[k], b.start_share[k], "start_share", update);
      expect_close(a.level_success[k], b.level_success[k], "level_success", update);
    }
  }
}

void expect_same_parameters(const std::string& ranks_dir, const std::string& alone_dir) {
  const gnn::PolicyNet a = gnn::load_model(trained_model_dir(ranks_dir)), b = gnn::load_model(trained_model_dir(alone_dir));
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  double largest = 0;
  for (const auto& item : pb) largest = std::max(largest, (pa[item.key()] - item.value()).abs().max().item<double>());
  EXPECT_LT(largest, 1e-5) << "parameters of the ranks' model against the single process's";
}

TEST(DataParallel, TwoRanksTrainWhatOneProcessTrains) {
  const TrainConfig config = small_config();
  const std::string alone = fresh_dir("alone");
  TrainOptions options;
  options.out_dir = alone;
  options.progress = false;
  const TrainSummary reference = train(config, options);

  const std::vector<std::string> dirs{fresh_dir("rank0"), fresh_dir("rank1")};
  const std::vector<TrainSummary> summaries = train_on_ranks(config, dirs);
  expect_same_log(summaries[0].log, reference.log);
  expect_same_log(summaries[1].log, reference.log);  // every rank logs the same statistics
  expect_same_parameters(dirs[0], alone);
  EXPECT_TRUE(fs::exists(dirs[0] + "/metrics.csv"));
  EXPECT_FALSE(fs::exists(dirs[1])) << "only rank 0 writes files";
  EXPECT_FALSE(fs::exists(dirs[0] + "/checkpoints")) << "checkpoints hold one process's environments";
}

// Every rank evaluates the validation starts (their weights are equal) and chooses the same update;
// rank 0 writes the selected and the last model.
TEST(DataParallel, EveryRankSelectsTheSameModel) {
  TrainConfig config = small_config();
  config.select_every = 1;
  config.select_episodes = 4;
  const std::vector<std::string> dirs{fresh_dir("select_rank0"), fresh_dir("select_rank1")};
  const std::vector<TrainSummary> summaries = train_on_ranks(config, dirs);
  EXPECT_GT(summaries[0].selected_update, 0);
  EXPECT_EQ(summaries[0].selected_update, summaries[1].selected_update);
  ASSERT_EQ(summaries[0].log.size(), summaries[1].log.size());
  for (std::size_t u = 0; u < summaries[0].log.size(); ++u)
    EXPECT_EQ(summaries[0].log[u].validation_success, summaries[1].log[u].validation_success) << u + 1;
  for (const char* file : {"selection.json", "last-model/model.pt", "model/model.pt"})
    EXPECT_TRUE(fs::exists(dirs[0] + "/" + file)) << file;
  EXPECT_FALSE(fs::exists(dirs[1]));
}

// 3 environments on 2 ranks (2 + 1) and minibatches of 2: rank 1 often has no sample in one.
TrainConfig uneven_config() {
  TrainConfig config = small_config();
  config.num_envs = 3;
  config.batch_size = 2;
  config.n_steps = 16;
  config.n_epochs = 1;
  config.total_steps = 2 * 16 * 3;
  return config;
}

// The ranks' log and parameters against one process's, for `config`; returns the one process's log.
std::vector<UpdateLog> expect_ranks_train_what_one_process_trains(const TrainConfig& config, const std::string& name) {
  const std::string alone = fresh_dir(name + "_alone");
  TrainOptions options;
  options.out_dir = alone;
  options.progress = false;
  const TrainSummary reference = train(config, options);
  const std::vector<std::string> dirs{fresh_dir(name + "_rank0"), fresh_dir(name + "_rank1")};
  expect_same_log(train_on_ranks(config, dirs)[0].log, reference.log);
  expect_same_parameters(dirs[0], alone);
  return reference.log;
}

TEST(DataParallel, UnevenSharesAndARankWithoutSamplesInSomeMinibatches) {
  expect_ranks_train_what_one_process_trains(uneven_config(), "uneven");
}

// target_kl: the KL summed over the ranks stops every rank at the minibatch where one process stops,
// also where the rank without samples in it has nothing to add (a large constant learning rate, so that
// the updates do stop before their last step).
TEST(DataParallel, TargetKlStopsEveryRankWhereOneProcessStops) {
  TrainConfig config = uneven_config();
  config.anneal_lr = false;
  config.learning_rate = 3e-3;
  config.target_kl = 1e-4;
  const int full_steps = config.n_steps * config.num_envs / config.batch_size;
  int stopped = 0;
  for (const UpdateLog& row : expect_ranks_train_what_one_process_trains(config, "target_kl"))
    stopped += row.minibatch_steps < full_steps;
  EXPECT_GT(stopped, 0) << "no update stopped early: the test does not reach target_kl";
}

TEST(DataParallel, UnsupportedSettingsAreRefusedOnEveryRank) {
  TrainConfig config = small_config();
  config.imitation_greedy_rows = 2;
  const int port = free_port();
  std::vector<std::string> errors(2);
  std::vector<std::thread> ranks;
  for (int r = 0; r < 2; ++r)
    ranks.emplace_back([&, r] {
      try {
        GlooCommunicator communicator({r, 2, "127.0.0.1", port, 60});
        TrainOptions options;
        options.out_dir = fresh_dir("refused");
        options.ranks = &communicator;
        train(config, options);
      } catch (const std::invalid_argument& e) {
        errors[r] = e.what();
      }
    });
  for (std::thread& t : ranks) t.join();
  for (const std::string& e : errors) EXPECT_NE(e.find("imitation_greedy_rows"), std::string::npos) << e;
}

TEST(DataParallel, EnvironmentsAreSplitInContiguousBlocks) {
  EXPECT_EQ(env_share(16, 0, 2).first, 0);
  EXPECT_EQ(env_share(16, 1, 2).first, 8);
  EXPECT_EQ(env_share(16, 1, 2).count, 8);
  // 7 over 3: 3, 2, 2.
  EXPECT_EQ(env_share(7, 0, 3).count, 3);
  EXPECT_EQ(env_share(7, 1, 3).first, 3);
  EXPECT_EQ(env_share(7, 2, 3).first, 5);
  EXPECT_EQ(env_share(7, 2, 3).count, 2);
  EXPECT_TRUE(env_share(7, 1, 3).owns(4));
  EXPECT_FALSE(env_share(7, 1, 3).owns(5));
  EXPECT_THROW(env_share(1, 0, 2), std::invalid_argument);
}

TEST(DataParallel, ARankThatNeverComesIsAnErrorAtTheTimeout) {
  try {
    GlooCommunicator communicator({0, 2, "127.0.0.1", free_port(), 1.5});
    FAIL() << "joined a group whose other rank never came";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("could not join"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cubeswarm::ppo
