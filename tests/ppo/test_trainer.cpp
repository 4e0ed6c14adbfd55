#include "ppo/trainer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "gnn/model_io.hpp"
#include "env/target.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/evaluate.hpp"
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

// The tiny run with both new paths on: the adaptive curriculum and the imitation loss.
TrainConfig tiny_config_with_demonstrations() {
  TrainConfig c = tiny_config();
  c.curriculum = true;
  c.curriculum_max = 4;
  c.curriculum_window = 4;
  c.imitation_coef = 1;
  c.imitation_greedy_rows = 4;
  c.anneal_lr = true;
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

// metrics.csv keeps 10 significant digits.
void expect_near_shares(const std::array<double, kLoggedLevels>& a, const std::array<double, kLoggedLevels>& b,
                        int update) {
  for (int k = 0; k < kLoggedLevels; ++k) EXPECT_NEAR(a[k], b[k], 1e-9) << "update " << update << " level " << k;
}

void expect_same_parameters(const std::string& a, const std::string& b) {
  const auto pa = parameters_of(a), pb = parameters_of(b);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "parameter " << i;
}

// Whether the two runs' models differ in any parameter.
bool parameters_differ(const std::string& a, const std::string& b) {
  const auto pa = parameters_of(a), pb = parameters_of(b);
  for (std::size_t i = 0; i < pa.size() && i < pb.size(); ++i)
    if (!torch::equal(pa[i], pb[i])) return true;
  return pa.size() != pb.size();
}

// Trains `c` into `dir`, killed after update 3 (the checkpoint of update 2 remains), then resumed there.
TrainSummary crashed_and_resumed(const TrainConfig& c, const std::string& dir) {
  TrainOptions crash{dir, false, false, [](const UpdateLog& row) {
                       if (row.update == 3) throw std::runtime_error("simulated crash");
                     }};
  EXPECT_THROW(train(c, crash), std::runtime_error);
  return train(c, {dir, true, false, {}});
}

// The greedy success of dir's model/ on c's validation starts, evaluated as model selection does.
double revalidated_success(const TrainConfig& c, const std::string& dir) {
  EvalConfig validation;
  validation.episodes = c.select_episodes;
  validation.seed = c.select_seed;
  validation.end_loops = true;
  validation.optimal = false;
  validation.max_steps = c.episode_steps;
  gnn::PolicyNet model = gnn::load_model(trained_model_dir(dir));
  validation.radius = model->receptive_radius();
  return evaluate(*model, env::resolve_target(c.target), validation).success_rate;
}

// Equal, or both NaN (a statistic of no episode).
bool same_or_both_nan(double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }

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
  for (const char* file : {"config.json", "metrics.csv", "model/model.pt", "model/model.json"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / file)) << file;
  EXPECT_EQ(read_metrics_csv(dir + "/metrics.csv", 1000).size(), 4u);
  fs::remove_all(dir);
}

// A counter column holding a number no integer can hold used to be converted anyway (undefined
// behaviour; tests/fuzz/regressions/checkpoint): it is a malformed row now.
TEST(Metrics, CounterColumnsRefuseValuesTheyCannotHold) {
  const std::string path = fresh_dir("metrics") + "/metrics.csv";
  fs::create_directories(fs::path(path).parent_path());
  for (const char* row : {"1e300,5,1", "1,9.3e18,1", "1,5,nan", "2.5,5,1", "-3e9,5,1"}) {
    std::ofstream(path) << "update,steps,episodes\n" << row << "\n";
    EXPECT_THROW(read_metrics_csv(path, 1000), std::runtime_error) << row;
  }
  std::ofstream(path) << "update,steps,episodes,success_rate\n3,4096,7,nan\n";
  const std::vector<UpdateLog> log = read_metrics_csv(path, 1000);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].steps, 4096);
  EXPECT_TRUE(std::isnan(log[0].success_rate));
}

// The tiny run on several sizes at once: every episode draws one of line:5 … line:9.
TrainConfig tiny_config_of_sizes() {
  TrainConfig c = tiny_config_with_demonstrations();
  c.target = "line:5-9";
  c.episode_steps = 0;  // each size its own S_max
  return c;
}

// The tiny run on several sizes with greedy shadow environments feeding the reversal loss (window 4).
TrainConfig tiny_config_with_greedy_revisits() {
  TrainConfig c = tiny_config_of_sizes();
  c.greedy_revisit_rows = 8;
  c.revisit_window = 4;
  return c;
}

// Those greedy revisit rows also trained by their own advantages, with the move bound's shaping.
TrainConfig tiny_config_with_greedy_advantages() {
  TrainConfig c = tiny_config_with_greedy_revisits();
  c.shaping_coef = 1;
  c.greedy_advantage_coef = 0.5;
  return c;
}

// Those greedy revisit rows with shadow episodes that end on loops and start from random growth.
TrainConfig tiny_config_with_greedy_loops() {
  TrainConfig c = tiny_config_with_greedy_revisits();
  c.greedy_end_loops = true;
  c.greedy_random_starts = true;
  return c;
}

// The tiny run with the curriculum's short starts (episodes that reach the target early on) and a
// self-imitation replay small enough to drop states.
TrainConfig tiny_config_with_self_imitation() {
  TrainConfig c = tiny_config();
  c.curriculum = true;
  c.curriculum_max = 4;
  c.curriculum_window = 4;
  c.end_loops = true;
  c.self_imitation_coef = 1;
  c.self_imitation_rows = 4;
  c.self_imitation_capacity = 60;
  return c;
}

// 0: plain, 1: curriculum and demonstrations, 2: several sizes, 3: several sizes with greedy revisit rows,
// 4: those with greedy advantages, 5: those with shadow episodes that end on loops, from random starts,
// 6: self-imitation.
class TrainPaths : public ::testing::TestWithParam<int> {
 protected:
  TrainConfig config() const {
    switch (GetParam()) {
      case 0: return tiny_config();
      case 1: return tiny_config_with_demonstrations();
      case 2: return tiny_config_of_sizes();
      case 3: return tiny_config_with_greedy_revisits();
      case 4: return tiny_config_with_greedy_advantages();
      case 5: return tiny_config_with_greedy_loops();
      default: return tiny_config_with_self_imitation();
    }
  }
};
INSTANTIATE_TEST_SUITE_P(PlainDemonstrationsSizesGreedy, TrainPaths, ::testing::Values(0, 1, 2, 3, 4, 5, 6));

TEST_P(TrainPaths, SameSeedSameResult) {
  const std::string a = fresh_dir("seed_a"), b = fresh_dir("seed_b");
  const TrainSummary sa = train(config(), {a, false, false, {}});
  const TrainSummary sb = train(config(), {b, false, false, {}});
  for (std::size_t i = 0; i < sa.log.size(); ++i) {
    EXPECT_EQ(sa.log[i].policy_loss, sb.log[i].policy_loss);
    EXPECT_EQ(sa.log[i].value_loss, sb.log[i].value_loss);
    EXPECT_EQ(sa.log[i].episodes, sb.log[i].episodes);
    EXPECT_TRUE(same_or_both_nan(sa.log[i].episode_return, sb.log[i].episode_return)) << "update " << i + 1;
    EXPECT_EQ(sa.log[i].reversal_loss, sb.log[i].reversal_loss);
    EXPECT_TRUE(same_or_both_nan(sa.log[i].greedy_revisit_share, sb.log[i].greedy_revisit_share)) << "update " << i + 1;
    EXPECT_TRUE(same_or_both_nan(sa.log[i].greedy_policy_loss, sb.log[i].greedy_policy_loss)) << "update " << i + 1;
    EXPECT_EQ(sa.log[i].imitation_loss, sb.log[i].imitation_loss);
    EXPECT_EQ(sa.log[i].start_share, sb.log[i].start_share);
  }
  expect_same_parameters(a, b);
  TrainConfig other = config();
  other.seed = 4;
  const std::string c = fresh_dir("seed_c");
  const TrainSummary sc = train(other, {c, false, false, {}});
  EXPECT_NE(sa.log.back().policy_loss, sc.log.back().policy_loss);
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST_P(TrainPaths, ResumeFromCheckpointContinuesExactly) {
  const std::string straight = fresh_dir("straight"), interrupted = fresh_dir("interrupted");
  const TrainSummary full = train(config(), {straight, false, false, {}});
  // Stop after update 3: the last checkpoint is update 2, so update 3 is redone after resuming.
  const TrainSummary resumed = crashed_and_resumed(config(), interrupted);
  ASSERT_EQ(resumed.log.size(), full.log.size());
  for (std::size_t i = 0; i < full.log.size(); ++i) {
    EXPECT_EQ(resumed.log[i].update, full.log[i].update);
    EXPECT_FLOAT_EQ(float(resumed.log[i].policy_loss), float(full.log[i].policy_loss)) << "update " << i + 1;
    EXPECT_FLOAT_EQ(float(resumed.log[i].value_loss), float(full.log[i].value_loss)) << "update " << i + 1;
    expect_near_shares(resumed.log[i].start_share, full.log[i].start_share, int(i) + 1);
    EXPECT_EQ(resumed.log[i].labelled_states, full.log[i].labelled_states) << "update " << i + 1;
    EXPECT_FLOAT_EQ(float(resumed.log[i].reversal_loss), float(full.log[i].reversal_loss)) << "update " << i + 1;
  }
  expect_same_parameters(straight, interrupted);
  for (const auto& d : {straight, interrupted}) fs::remove_all(d);
}

// The same first rollout (same seed, weights and draws) with the shortened episodes' rewards at the target's
// S_max: the actions agree, the returns do not; the setting is written to config.json.
TEST(Train, FullBudgetRewardRescalesTheCurriculumsShortEpisodes) {
  TrainConfig c = tiny_config_with_demonstrations();
  c.imitation_coef = 0, c.imitation_greedy_rows = 0;
  c.total_steps = 64 * 2;  // one update: level-1 starts end after 20 of S_max 30 steps
  const std::string off = fresh_dir("full_budget_off"), on = fresh_dir("full_budget_on");
  const TrainSummary literal = train(c, {off, false, false, {}});
  c.curriculum_full_budget_reward = true;
  const TrainSummary full = train(c, {on, false, false, {}});
  EXPECT_TRUE(load_train_config(on).curriculum_full_budget_reward);
  ASSERT_GT(literal.log[0].episodes, 0);
  EXPECT_EQ(full.log[0].episodes, literal.log[0].episodes);
  EXPECT_EQ(full.log[0].episode_length, literal.log[0].episode_length);
  EXPECT_NE(full.log[0].episode_return, literal.log[0].episode_return);
  for (const auto& d : {off, on}) fs::remove_all(d);
}

TEST(Train, CurriculumStartsAtOneMoveAndImitationLabelsEveryState) {
  TrainConfig c = tiny_config_with_demonstrations();
  c.total_steps = 6 * 64 * 2;
  std::vector<UpdateLog> rows;
  const std::string dir = fresh_dir("curriculum");
  train(c, {dir, false, false, [&](const UpdateLog& row) { rows.push_back(row); }});
  ASSERT_EQ(rows.size(), 6u);
  // Before any episode: no random growth, the first level weighted 1 + ε against ε for m = 2 and 4.
  EXPECT_EQ(rows[0].start_random_share, 0);
  const double eps = c.curriculum_floor;
  EXPECT_NEAR(rows[0].start_share[0], (1 + eps) / (1 + 3 * eps), 1e-12);
  EXPECT_NEAR(rows[0].start_share[2], eps / (1 + 3 * eps), 1e-12);
  EXPECT_EQ(rows[0].start_share[3], 0);  // m = 8 is beyond curriculum_max
  for (const UpdateLog& row : rows) {
    double total = row.start_random_share;
    for (double share : row.start_share) total += share;
    EXPECT_NEAR(total, 1, 1e-12) << "update " << row.update;
    EXPECT_TRUE(std::isfinite(row.level_success[0]));
    EXPECT_TRUE(std::isnan(row.level_success[3]));
    EXPECT_GT(row.imitation_loss, 0);
    EXPECT_GE(row.optimal_action_share, 0);
    EXPECT_LE(row.optimal_action_share, 1);
    EXPECT_EQ(row.labelled_states, row.steps + row.update * c.n_steps) << "rollout states plus the greedy environment's";
  }
  // The distribution follows success: once a level succeeded, random growth joins the mix.
  const auto learned = std::find_if(rows.begin(), rows.end(), [](const UpdateLog& r) { return r.level_success[0] > 0; });
  ASSERT_NE(learned, rows.end()) << "no perturbed start was ever solved";
  if (learned + 1 != rows.end()) {
    EXPECT_GE((learned + 1)->start_random_share, c.curriculum_random_min);
  }
  const std::vector<UpdateLog> csv = read_metrics_csv(dir + "/metrics.csv", 100);
  ASSERT_EQ(csv.size(), rows.size());
  expect_near_shares(csv.back().start_share, rows.back().start_share, rows.back().update);
  EXPECT_EQ(csv.back().labelled_states, rows.back().labelled_states);
  fs::remove_all(dir);
}

TEST(Train, ImitationIsOffBeyondTheSolver) {
  TrainConfig c = tiny_config_with_demonstrations();
  c.total_steps = 64 * 2;
  const std::string dir = fresh_dir("imitation12"), shape = dir + "-line12.txt";
  std::ofstream(shape) << "############\n";
  c.target = shape;
  const TrainSummary summary = train(c, {dir, false, false, {}});
  EXPECT_EQ(summary.log.back().labelled_states, 0);
  EXPECT_TRUE(std::isnan(summary.log.back().optimal_action_share));
  const TrainConfig resolved = load_train_config(dir);
  EXPECT_EQ(resolved.imitation_coef, 0);
  EXPECT_EQ(resolved.imitation_greedy_rows, 0);
  EXPECT_TRUE(resolved.curriculum);
  fs::remove_all(dir);
  fs::remove(shape);
}

// Beyond the solver the planner labels the shadow's states: its imitation loss is logged and changes
// the model, the labelled states are the shadow's, and a resumed run continues exactly (the labels are a
// function of the state alone).
TEST(Train, PlannerImitationLabelsTheShadowsStatesBeyondTheSolver) {
  TrainConfig c = tiny_config_with_demonstrations();
  c.target = "line:17";  // above 16 cubes the planner walks alone, without its A* (quick)
  c.imitation_source = "planner";
  const std::string dir = fresh_dir("planner_imitation"), without = fresh_dir("planner_imitation_off"),
                    interrupted = fresh_dir("planner_imitation_resumed");
  const TrainSummary with = train(c, {dir, false, false, {}});
  const TrainConfig resolved = load_train_config(dir);
  EXPECT_EQ(resolved.imitation_source, "planner");
  EXPECT_DOUBLE_EQ(resolved.imitation_coef, 1);
  EXPECT_EQ(resolved.imitation_greedy_rows, 4);
  long long labelled_before = 0;
  for (const UpdateLog& row : with.log) {
    EXPECT_GT(row.imitation_loss, 0) << "update " << row.update;
    EXPECT_TRUE(std::isfinite(row.imitation_loss)) << "update " << row.update;
    EXPECT_GE(row.optimal_action_share, 0);
    EXPECT_LE(row.optimal_action_share, 1);
    // One shadow environment's states (not the rollout's), but for any at the target.
    EXPECT_GT(row.labelled_states, labelled_before) << "update " << row.update;
    EXPECT_LE(row.labelled_states - labelled_before, c.n_steps) << "update " << row.update;
    labelled_before = row.labelled_states;
  }
  c.imitation_source = "solver";  // beyond the solver: no demonstrations
  const TrainSummary plain = train(c, {without, false, false, {}});
  EXPECT_EQ(plain.log.back().labelled_states, 0);
  EXPECT_TRUE(parameters_differ(dir, without));
  c.imitation_source = "planner";
  const TrainSummary resumed = crashed_and_resumed(c, interrupted);
  ASSERT_EQ(resumed.log.size(), with.log.size());
  for (std::size_t i = 0; i < with.log.size(); ++i)
    EXPECT_FLOAT_EQ(float(resumed.log[i].imitation_loss), float(with.log[i].imitation_loss)) << "update " << i + 1;
  expect_same_parameters(dir, interrupted);
  // Labels only where the shadow moved back: no loss in an update without a move back, some with them.
  const std::string revisits = fresh_dir("planner_revisits");
  c.greedy_revisit_rows = 4;
  c.revisit_window = 8;
  c.imitation_source = "planner-revisits";
  const TrainSummary on_revisits = train(c, {revisits, false, false, {}});
  double most = 0;
  ASSERT_EQ(on_revisits.log.size(), with.log.size());
  for (const UpdateLog& row : on_revisits.log) {
    EXPECT_GE(row.imitation_loss, -1e-6) << "update " << row.update;  // −log of a sum that is 1 up to rounding
    if (row.greedy_revisit_share == 0) {
      EXPECT_NEAR(row.imitation_loss, 0, 1e-6) << "update " << row.update;
    }
    most = std::max(most, row.imitation_loss);
  }
  EXPECT_GT(most, 1e-3) << "no shadow row that moved back got the planner's label";
  fs::remove_all(revisits);
  c.target = "line:9-17";
  EXPECT_THROW(train(c, {fresh_dir("planner_range"), false, false, {}}), std::invalid_argument);
  for (const auto& d : {dir, without, interrupted}) fs::remove_all(d);
}

TEST(Train, SeveralSizesResolveWithoutImitationAndEachSizeItsOwnLimit) {
  const std::string dir = fresh_dir("sizes");
  TrainConfig c = tiny_config_of_sizes();
  c.total_steps = 64 * 2;
  const TrainSummary summary = train(c, {dir, false, false, {}});
  EXPECT_GT(summary.log.back().episodes, 0);
  const TrainConfig resolved = load_train_config(dir);
  EXPECT_EQ(resolved.imitation_coef, 0) << "labels come from one target's solver";
  EXPECT_EQ(resolved.episode_steps, 0);
  EXPECT_EQ(resolved.target, "line:5-9");
  fs::remove_all(dir);
}

// Shaping: off and unwritten by default (earlier runs' configs stay as planned); on, written, read back,
// a different model from the same seed; negative weights and other swarms refused.
TEST(Train, ShapingIsSavedAndChangesTraining) {
  EXPECT_EQ(TrainConfig{}.shaping_coef, 0);
  TrainConfig c = tiny_config();
  c.total_steps = 2 * 64 * 2;
  EXPECT_FALSE(to_json(c).contains("shaping_coef"));
  const std::string off = fresh_dir("shaping_off"), on = fresh_dir("shaping_on");
  train(c, {off, false, false, {}});
  c.shaping_coef = 2;
  EXPECT_EQ(to_json(c).at("shaping_coef"), 2);
  train(c, {on, false, false, {}});
  EXPECT_EQ(load_train_config(on).shaping_coef, 2);
  EXPECT_EQ(load_train_config(off).shaping_coef, 0);
  EXPECT_TRUE(parameters_differ(off, on)) << "shaping changes the rewards, so the updates";
  c.shaping_coef = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.shaping_coef = 1;
  set_swarm(c, "slide2d");
  EXPECT_THROW(validate(c), std::invalid_argument);
  fs::remove_all(off), fs::remove_all(on);
}

// The reversal loss (on by default): zero and unwritten when off (the configs of earlier runs stay as
// planned, and read back as off); on, a positive loss every update, a different model from the same
// seed, and the share of steps that moved a cube straight back logged either way (an untrained policy
// does so often).
TEST(Train, ReversalLossIsLoggedAndChangesTraining) {
  EXPECT_EQ(TrainConfig{}.reversal_coef, 1);
  EXPECT_EQ(train_config_from_json(nlohmann::json::object()).reversal_coef, 1) << "a user's config without the key";
  TrainConfig c = tiny_config();
  c.total_steps = 2 * 64 * 2;
  c.reversal_coef = 0;
  const std::string off = fresh_dir("reversal_off"), on = fresh_dir("reversal_on");
  const TrainSummary plain = train(c, {off, false, false, {}});
  EXPECT_FALSE(to_json(c).contains("reversal_coef"));
  EXPECT_EQ(load_train_config(off).reversal_coef, 0) << "a saved config without the key";
  c.reversal_coef = 0.5;
  EXPECT_EQ(to_json(c).at("reversal_coef"), 0.5);
  EXPECT_EQ(train_config_from_json(to_json(c)).reversal_coef, 0.5);
  const TrainSummary with = train(c, {on, false, false, {}});
  for (const UpdateLog& u : plain.log) {
    EXPECT_EQ(u.reversal_loss, 0);
    EXPECT_GT(u.reversal_share, 0) << "update " << u.update;
  }
  for (const UpdateLog& u : with.log) EXPECT_GT(u.reversal_loss, 0) << "update " << u.update;
  EXPECT_EQ(plain.log[0].reversal_share, with.log[0].reversal_share) << "the first rollout comes before any update";
  EXPECT_TRUE(parameters_differ(off, on));
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  EXPECT_NEAR(read.back().reversal_loss, with.log.back().reversal_loss, 1e-9);
  fs::remove_all(off);
  fs::remove_all(on);
}

// Greedy revisit rows: off and unwritten by default; on, written and read back, the shadow's share of
// moves back logged every update (NaN when off) and the greedy episodes' success, a different model
// from the same seed; negative counts and a run without the reversal loss refused.
TEST(Train, GreedyRevisitRowsAreSavedAndLogTheShadowsMovesBack) {
  EXPECT_EQ(TrainConfig{}.greedy_revisit_rows, 0);
  TrainConfig c = tiny_config();
  c.revisit_window = 4;
  EXPECT_FALSE(to_json(c).contains("greedy_revisit_rows"));
  const std::string off = fresh_dir("greedy_revisit_off"), on = fresh_dir("greedy_revisit_on");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.greedy_revisit_rows = 8;
  EXPECT_EQ(to_json(c).at("greedy_revisit_rows"), 8);
  const TrainSummary with = train(c, {on, false, false, {}});
  EXPECT_EQ(load_train_config(on).greedy_revisit_rows, 8);
  EXPECT_EQ(load_train_config(off).greedy_revisit_rows, 0);
  bool greedy_episodes = false;
  for (std::size_t i = 0; i < with.log.size(); ++i) {
    EXPECT_TRUE(std::isnan(plain.log[i].greedy_revisit_share));
    EXPECT_GE(with.log[i].greedy_revisit_share, 0) << "update " << i + 1;
    EXPECT_LE(with.log[i].greedy_revisit_share, 1) << "update " << i + 1;
    greedy_episodes |= std::isfinite(with.log[i].greedy_success_rate);
  }
  EXPECT_TRUE(greedy_episodes) << "episodes of 30 steps end within a rollout of 64";
  EXPECT_GT(with.log[0].reversal_loss, plain.log[0].reversal_loss) << "the shadow rows add to the loss";
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  EXPECT_NEAR(read.back().greedy_revisit_share, with.log.back().greedy_revisit_share, 1e-9);
  EXPECT_TRUE(parameters_differ(off, on));
  c.greedy_revisit_rows = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.greedy_revisit_rows = 8;
  c.reversal_coef = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  fs::remove_all(off), fs::remove_all(on);
}

// Self-imitation: off and unwritten by default; on, written and read back, the replay filled from the
// first update on (so that the resumed run of TrainPaths 6 depends on its checkpoint), kept within its
// capacity and saved in the checkpoints, its loss logged (NaN when off); the first rollout is the same,
// the model is not; bad weights and sizes refused.
TEST(Train, SelfImitationIsSavedAndLearnsFromTheSuccessfulEpisodes) {
  EXPECT_EQ(TrainConfig{}.self_imitation_coef, 0);
  TrainConfig c = tiny_config_with_self_imitation();
  c.self_imitation_coef = 0;
  EXPECT_FALSE(to_json(c).contains("self_imitation_coef"));
  EXPECT_FALSE(to_json(c).contains("self_imitation_rows"));
  const std::string off = fresh_dir("self_imitation_off"), on = fresh_dir("self_imitation_on");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.self_imitation_coef = 1;
  EXPECT_EQ(to_json(c).at("self_imitation_rows"), 4);
  const TrainSummary with = train(c, {on, false, false, {}});
  const TrainConfig saved = load_train_config(on);
  EXPECT_EQ(saved.self_imitation_coef, 1);
  EXPECT_EQ(saved.self_imitation_capacity, 60);
  EXPECT_EQ(load_train_config(off).self_imitation_coef, 0);
  EXPECT_EQ(plain.log[0].episodes, with.log[0].episodes);
  EXPECT_EQ(plain.log[0].success_rate, with.log[0].success_rate);
  EXPECT_GT(with.log[0].self_imitation_states, 0) << "level-1 starts reach the target in the first rollout";
  for (std::size_t i = 0; i < with.log.size(); ++i) {
    EXPECT_TRUE(std::isnan(plain.log[i].self_imitation_loss));
    EXPECT_EQ(plain.log[i].self_imitation_states, 0);
    EXPECT_LE(with.log[i].self_imitation_states, 60) << "update " << i + 1;
    EXPECT_TRUE(std::isfinite(with.log[i].self_imitation_loss)) << "update " << i + 1;
    EXPECT_GE(with.log[i].self_imitation_positive, 0);
    EXPECT_LE(with.log[i].self_imitation_positive, 1);
  }
  EXPECT_TRUE(fs::exists(fs::path(on) / "checkpoints" / "update-00002" / "self-imitation.bin"));
  EXPECT_FALSE(fs::exists(fs::path(off) / "checkpoints" / "update-00002" / "self-imitation.bin"));
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  EXPECT_EQ(read.back().self_imitation_states, with.log.back().self_imitation_states);
  EXPECT_NEAR(read.back().self_imitation_loss, with.log.back().self_imitation_loss, 1e-9);
  EXPECT_TRUE(parameters_differ(off, on));
  c.self_imitation_coef = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.self_imitation_coef = 1;
  c.self_imitation_rows = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  fs::remove_all(off), fs::remove_all(on);
}

// Greedy advantages: off and unwritten by default; on, written and read back, their loss logged every
// update (NaN when off), a different model from the same run without them; negative weights and a run
// without shadow rows refused.
TEST(Train, GreedyAdvantagesAreSavedAndLogTheirLoss) {
  EXPECT_EQ(TrainConfig{}.greedy_advantage_coef, 0);
  TrainConfig c = tiny_config();
  c.shaping_coef = 1;
  c.greedy_revisit_rows = 8;
  EXPECT_FALSE(to_json(c).contains("greedy_advantage_coef"));
  const std::string off = fresh_dir("greedy_advantage_off"), on = fresh_dir("greedy_advantage_on");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.greedy_advantage_coef = 0.5;
  EXPECT_EQ(to_json(c).at("greedy_advantage_coef"), 0.5);
  const TrainSummary with = train(c, {on, false, false, {}});
  EXPECT_EQ(load_train_config(on).greedy_advantage_coef, 0.5);
  EXPECT_EQ(load_train_config(off).greedy_advantage_coef, 0);
  ASSERT_EQ(plain.log.size(), with.log.size());
  for (std::size_t i = 0; i < with.log.size(); ++i) {
    EXPECT_TRUE(std::isnan(plain.log[i].greedy_policy_loss)) << "update " << i + 1;
    EXPECT_TRUE(std::isfinite(with.log[i].greedy_policy_loss)) << "update " << i + 1;
  }
  EXPECT_EQ(plain.log[0].greedy_revisit_share, with.log[0].greedy_revisit_share)
      << "the first rollout comes before any update, and the shadow's moves are the arg-max either way";
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  EXPECT_NEAR(read.back().greedy_policy_loss, with.log.back().greedy_policy_loss, 1e-9);
  EXPECT_TRUE(parameters_differ(off, on));
  c.greedy_advantage_coef = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.greedy_advantage_coef = 0.5;
  c.greedy_revisit_rows = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  fs::remove_all(off), fs::remove_all(on);
}

// target_kl: off and unwritten by default, every update then takes n_epochs passes of minibatch steps;
// so small that one step of a large constant learning rate exceeds it, each update stops after its first
// step (the first minibatch's KL is float rounding, below 1.5e-7: the policy is the rollout's; the
// second's was 2e-6 or more); logged, read back from metrics.csv and written to config.json; a crashed
// run resumes exactly; negative refused.
TEST(Train, TargetKlStopsAnUpdateOnceThePolicyHasMoved) {
  TrainConfig c = tiny_config();
  c.anneal_lr = false;
  c.learning_rate = 3e-3;
  EXPECT_EQ(c.target_kl, 0);
  EXPECT_FALSE(to_json(c).contains("target_kl"));
  const int full_steps = c.n_epochs * (c.n_steps * c.num_envs / c.batch_size);
  const std::string off = fresh_dir("target_kl_off"), on = fresh_dir("target_kl_on"), crashed = fresh_dir("target_kl_crashed");
  for (const UpdateLog& row : train(c, {off, false, false, {}}).log) EXPECT_EQ(row.minibatch_steps, full_steps);
  c.target_kl = 3e-7;
  EXPECT_EQ(to_json(c).at("target_kl"), 3e-7);
  const TrainSummary stopped = train(c, {on, false, false, {}});
  for (const UpdateLog& row : stopped.log) EXPECT_EQ(row.minibatch_steps, 1) << "update " << row.update;
  EXPECT_EQ(load_train_config(on).target_kl, 3e-7);
  EXPECT_EQ(read_metrics_csv(on + "/metrics.csv", 1 << 30).back().minibatch_steps, 1);
  EXPECT_TRUE(parameters_differ(off, on));
  c.target_kl = 1e-4;  // in between (5 to 13 of 16 steps): the stop depends on the run, and a resumed run repeats it
  const std::string between = fresh_dir("target_kl_between");
  const TrainSummary full = train(c, {between, false, false, {}});
  const TrainSummary resumed = crashed_and_resumed(c, crashed);
  ASSERT_EQ(resumed.log.size(), full.log.size());
  for (std::size_t i = 0; i < full.log.size(); ++i) {
    EXPECT_GT(full.log[i].minibatch_steps, 1);
    EXPECT_LT(full.log[i].minibatch_steps, full_steps);
    EXPECT_EQ(resumed.log[i].minibatch_steps, full.log[i].minibatch_steps) << "update " << i + 1;
    EXPECT_FLOAT_EQ(float(resumed.log[i].policy_loss), float(full.log[i].policy_loss)) << "update " << i + 1;
  }
  expect_same_parameters(between, crashed);
  c.target_kl = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  for (const auto& d : {off, on, crashed, between}) fs::remove_all(d);
}

// Shadow episodes that end on loops and start from random growth: off and unwritten by default; on,
// written and read back, the shadow's loops logged (always 0 when off, some when on: an untrained
// arg-max policy cycles), each option a different model; either without shadow rows refused.
TEST(Train, GreedyEndLoopsAndRandomStartsAreSavedAndLogTheShadowsLoops) {
  EXPECT_FALSE(TrainConfig{}.greedy_end_loops);
  EXPECT_FALSE(TrainConfig{}.greedy_random_starts);
  TrainConfig c = tiny_config_with_greedy_revisits();
  EXPECT_FALSE(to_json(c).contains("greedy_end_loops"));
  EXPECT_FALSE(to_json(c).contains("greedy_random_starts"));
  const std::string off = fresh_dir("greedy_loops_off"), loops = fresh_dir("greedy_loops_on"),
                    random = fresh_dir("greedy_loops_random");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.greedy_end_loops = true;
  EXPECT_EQ(to_json(c).at("greedy_end_loops"), true);
  const TrainSummary with = train(c, {loops, false, false, {}});
  c.greedy_random_starts = true;
  EXPECT_EQ(to_json(c).at("greedy_random_starts"), true);
  train(c, {random, false, false, {}});
  EXPECT_TRUE(load_train_config(loops).greedy_end_loops);
  EXPECT_FALSE(load_train_config(loops).greedy_random_starts);
  EXPECT_TRUE(load_train_config(random).greedy_random_starts);
  EXPECT_FALSE(load_train_config(off).greedy_end_loops);
  double looped = 0;
  for (std::size_t i = 0; i < with.log.size(); ++i) {
    if (std::isfinite(plain.log[i].greedy_loop_rate)) {
      EXPECT_EQ(plain.log[i].greedy_loop_rate, 0) << "update " << i + 1;
    }
    if (std::isfinite(with.log[i].greedy_loop_rate)) looped += with.log[i].greedy_loop_rate;
  }
  EXPECT_GT(looped, 0);
  const std::vector<UpdateLog> read = read_metrics_csv(loops + "/metrics.csv", 1 << 30);
  EXPECT_TRUE(same_or_both_nan(read.back().greedy_loop_rate, with.log.back().greedy_loop_rate));
  EXPECT_TRUE(parameters_differ(off, loops));
  EXPECT_TRUE(parameters_differ(loops, random));
  c.greedy_revisit_rows = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.greedy_random_starts = false;
  EXPECT_THROW(validate(c), std::invalid_argument);
  fs::remove_all(off), fs::remove_all(loops), fs::remove_all(random);
}

// end_loops: a training episode that returns to a configuration ends there as a failure (terminated, not
// bootstrapped); the run logs the share of episodes loops ended, trains differently, and resumes exactly.
TEST(Train, EndLoopsEndsTrainingEpisodesAtTheirFirstReturn) {
  TrainConfig c = tiny_config();
  EXPECT_FALSE(to_json(c).contains("end_loops"));
  const std::string off = fresh_dir("end_loops_off"), on = fresh_dir("end_loops_on"), interrupted = fresh_dir("end_loops_resumed");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.end_loops = true;
  EXPECT_EQ(to_json(c).at("end_loops"), true);
  const TrainSummary looped = train(c, {on, false, false, {}});
  EXPECT_TRUE(load_train_config(on).end_loops);
  EXPECT_FALSE(load_train_config(off).end_loops);
  double loops = 0, shorter = 0;
  for (std::size_t i = 0; i < looped.log.size(); ++i) {
    EXPECT_TRUE(std::isnan(plain.log[i].loop_rate)) << "update " << i + 1;
    const double rate = looped.log[i].loop_rate;
    if (std::isnan(rate)) continue;  // no episode finished
    ASSERT_TRUE(rate >= 0 && rate <= 1) << "update " << i + 1;
    EXPECT_LE(rate + looped.log[i].success_rate, 1 + 1e-12) << "a loop is never a success";
    loops += rate;
    shorter += looped.log[i].episode_length < plain.log[i].episode_length;
  }
  EXPECT_GT(loops, 0) << "the untrained policy returns to configurations of its episode";
  EXPECT_GT(shorter, 0);
  EXPECT_TRUE(parameters_differ(off, on));
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  for (std::size_t i = 0; i < read.size(); ++i) {  // metrics.csv keeps 10 significant digits
    if (!same_or_both_nan(read[i].loop_rate, looped.log[i].loop_rate)) {
      EXPECT_NEAR(read[i].loop_rate, looped.log[i].loop_rate, 1e-9) << "update " << i + 1;
    }
  }
  crashed_and_resumed(c, interrupted);  // the episodes' configurations are in the checkpoint
  expect_same_parameters(on, interrupted);
  for (const auto& d : {off, on, interrupted}) fs::remove_all(d);
}

// Model selection evaluates every select_every updates and keeps the best policy (ties: the later) as
// model/, the final one as last-model/; the training itself is the run without it, also across a resume.
TEST(Train, ModelSelectionKeepsTheBestValidatedPolicyAndLeavesTrainingUnchanged) {
  TrainConfig c = tiny_config();
  EXPECT_EQ(c.select_every, 0);
  EXPECT_FALSE(to_json(c).contains("select_every"));
  EXPECT_FALSE(to_json(c).contains("select_seed"));
  const std::string off = fresh_dir("select_off"), on = fresh_dir("select_on"), interrupted = fresh_dir("select_resumed");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.select_every = 1;
  c.select_episodes = 6;
  EXPECT_EQ(to_json(c).at("select_every"), 1);
  EXPECT_EQ(train_config_from_json(to_json(c)).select_episodes, 6);
  const TrainSummary selected = train(c, {on, false, false, {}});
  EXPECT_EQ(load_train_config(on).select_every, 1);

  // Training unchanged: the same losses, and the final weights are the plain run's.
  ASSERT_EQ(selected.log.size(), plain.log.size());
  int best = 0;
  for (std::size_t i = 0; i < plain.log.size(); ++i) {
    EXPECT_EQ(selected.log[i].policy_loss, plain.log[i].policy_loss) << "update " << i + 1;
    EXPECT_TRUE(std::isnan(plain.log[i].validation_success));
    const double v = selected.log[i].validation_success;
    ASSERT_TRUE(v >= 0 && v <= 1) << "update " << i + 1;
    if (best == 0 || v >= selected.log[best - 1].validation_success) best = int(i) + 1;
  }
  const auto last = gnn::load_model(on + "/last-model")->parameters(), final_plain = parameters_of(off);
  ASSERT_EQ(last.size(), final_plain.size());
  for (std::size_t i = 0; i < last.size(); ++i) EXPECT_TRUE(torch::equal(last[i], final_plain[i])) << "parameter " << i;

  // model/ is the policy of the best validation: evaluated again it scores what was logged.
  EXPECT_EQ(selected.selected_update, best);
  EXPECT_EQ(selected.selected_success, selected.log[best - 1].validation_success);
  EXPECT_EQ(revalidated_success(c, on), selected.selected_success);
  std::ifstream json_file(on + "/selection.json");
  const nlohmann::json selection = nlohmann::json::parse(json_file);
  EXPECT_EQ(selection.at("selected_update"), best);
  EXPECT_EQ(selection.at("validations").size(), plain.log.size());
  EXPECT_EQ(selection.at("validations")[1].at("success_rate"), selected.log[1].validation_success);
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  EXPECT_NEAR(read.back().validation_success, selected.log.back().validation_success, 1e-9);

  // Killed after update 3 (resumed from the checkpoint of update 2): the same selection and the same model.
  const TrainSummary resumed = crashed_and_resumed(c, interrupted);
  EXPECT_EQ(resumed.selected_update, selected.selected_update);
  EXPECT_EQ(resumed.selected_success, selected.selected_success);
  expect_same_parameters(on, interrupted);

  c.select_episodes = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.select_episodes = 1, c.select_every = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  for (const auto& d : {off, on, interrupted}) fs::remove_all(d);
}

// The weight average (select_average) is validated beside the policy at every validation and chosen
// when strictly better; training and the policy's validations are those of the run without it, the
// checkpoints hold θ̄_t = d·θ̄_{t−1} + (1 − d)·θ_t (θ̄_1 = θ_1), and a resumed run ends with the same choice.
TEST(Train, WeightAverageIsValidatedBesideThePolicyAndLeavesTrainingUnchanged) {
  TrainConfig c = tiny_config();
  c.select_every = 1;
  c.select_episodes = 6;
  c.checkpoint_every = 1;
  EXPECT_FALSE(to_json(c).contains("select_average"));
  const std::string off = fresh_dir("average_off"), on = fresh_dir("average_on"), interrupted = fresh_dir("average_resumed");
  const TrainSummary plain = train(c, {off, false, false, {}});
  c.select_average = 0.5;
  EXPECT_EQ(to_json(c).at("select_average"), 0.5);
  const TrainSummary averaged = train(c, {on, false, false, {}});
  EXPECT_EQ(load_train_config(on).select_average, 0.5);

  ASSERT_EQ(averaged.log.size(), plain.log.size());
  int best = 0;
  double best_success = 0;
  bool best_average = false;
  for (std::size_t i = 0; i < plain.log.size(); ++i) {
    const UpdateLog &with = averaged.log[i], &without = plain.log[i];
    EXPECT_EQ(with.policy_loss, without.policy_loss) << "update " << i + 1;
    EXPECT_EQ(with.validation_success, without.validation_success) << "update " << i + 1;
    EXPECT_TRUE(std::isnan(without.validation_average_success));
    ASSERT_TRUE(with.validation_average_success >= 0 && with.validation_average_success <= 1) << "update " << i + 1;
    const bool from_average = with.validation_average_success > with.validation_success;
    const double success = std::max(with.validation_success, with.validation_average_success);
    if (best == 0 || success >= best_success) best = int(i) + 1, best_success = success, best_average = from_average;
  }
  EXPECT_EQ(averaged.log[0].validation_average_success, averaged.log[0].validation_success);  // θ̄_1 = θ_1
  EXPECT_EQ(averaged.selected_update, best);
  EXPECT_EQ(averaged.selected_success, best_success);
  EXPECT_EQ(averaged.selected_average, best_average);
  const auto last_plain = gnn::load_model(off + "/last-model")->parameters(),
             last = gnn::load_model(on + "/last-model")->parameters();
  ASSERT_EQ(last.size(), last_plain.size());
  for (std::size_t i = 0; i < last.size(); ++i) EXPECT_TRUE(torch::equal(last[i], last_plain[i])) << "parameter " << i;

  // The checkpoints' averages against their policies.
  auto weights = [&](const std::string& file) {
    gnn::PolicyNet net(c.model);
    torch::serialize::InputArchive archive;
    archive.load_from(file);
    net->load(archive);
    std::vector<torch::Tensor> out;
    for (const torch::Tensor& p : net->parameters()) out.push_back(p.detach().clone());
    return out;
  };
  auto checkpoint = [&](int update, const char* file) {
    char name[32];
    std::snprintf(name, sizeof name, "update-%05d/", update);
    return weights(on + "/checkpoints/" + name + file);
  };
  std::vector<torch::Tensor> expected = checkpoint(1, "model.pt");
  for (int update = 1; update <= int(plain.log.size()); ++update) {
    const std::vector<torch::Tensor> theta = checkpoint(update, "model.pt"), average = checkpoint(update, "average.pt");
    ASSERT_EQ(average.size(), theta.size());
    for (std::size_t i = 0; i < theta.size(); ++i) {
      if (update > 1) expected[i] = 0.5 * expected[i] + 0.5 * theta[i];
      EXPECT_TRUE(torch::allclose(average[i], expected[i], 1e-6, 1e-6)) << "update " << update << " parameter " << i;
    }
  }

  // model/ is what was chosen: evaluated again it scores what was logged.
  EXPECT_EQ(revalidated_success(c, on), averaged.selected_success);
  std::ifstream json_file(on + "/selection.json");
  const nlohmann::json selection = nlohmann::json::parse(json_file);
  EXPECT_EQ(selection.at("selected_from"), best_average ? "average" : "policy");
  EXPECT_EQ(selection.at("average_decay"), 0.5);
  EXPECT_EQ(selection.at("validations")[1].at("average_success_rate"), averaged.log[1].validation_average_success);
  const std::vector<UpdateLog> read = read_metrics_csv(on + "/metrics.csv", 1 << 30);
  EXPECT_NEAR(read.back().validation_average_success, averaged.log.back().validation_average_success, 1e-9);

  // Killed after update 3 (resumed from the checkpoint of update 2): the same choice and the same model.
  const TrainSummary resumed = crashed_and_resumed(c, interrupted);
  EXPECT_EQ(resumed.selected_update, averaged.selected_update);
  EXPECT_EQ(resumed.selected_average, averaged.selected_average);
  expect_same_parameters(on, interrupted);

  for (double bad : {1.0, -0.1}) {
    c.select_average = bad;
    EXPECT_THROW(validate(c), std::invalid_argument) << bad;
  }
  c.select_average = 0.5, c.select_every = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  for (const auto& d : {off, on, interrupted}) fs::remove_all(d);
}

// A run killed before its first checkpoint has nothing to resume: --resume starts from the beginning and
// ends exactly where a run without it does (issue 14).
TEST(Train, ResumeWithoutCheckpointStartsFromTheBeginning) {
  const std::string resumed = fresh_dir("nockpt"), fresh = fresh_dir("nockpt_fresh");
  train(tiny_config(), {resumed, true, false, {}});
  train(tiny_config(), {fresh, false, false, {}});
  const auto a = parameters_of(resumed), b = parameters_of(fresh);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i;
  fs::remove_all(resumed);
  fs::remove_all(fresh);
}

// Without the curriculum every start is random growth, and its windowed success estimate (successes over
// the last `curriculum_window` episodes, unfilled slots counted as failures) is still logged; a crashed
// run resumes it exactly.
TEST(Train, RandomGrowthSuccessIsLoggedWithoutTheCurriculum) {
  TrainConfig c = tiny_config();
  c.curriculum = false;
  const std::string full_dir = fresh_dir("random_growth_full"), crashed = fresh_dir("random_growth_crashed");
  const TrainSummary full = train(c, {full_dir, false, false, {}});
  double successes = 0;
  int episodes = 0, checked = 0;
  for (const UpdateLog& row : full.log) {
    EXPECT_EQ(row.start_random_share, 1) << "update " << row.update;
    if (row.episodes > 0) successes += std::round(row.success_rate * row.episodes);
    episodes += row.episodes;
    if (episodes == 0) {
      EXPECT_TRUE(std::isnan(row.random_growth_success)) << "update " << row.update;
    } else if (episodes <= c.curriculum_window) {
      EXPECT_DOUBLE_EQ(row.random_growth_success, successes / c.curriculum_window) << "update " << row.update;
      ++checked;
    }
  }
  ASSERT_GT(checked, 0) << "episodes of 30 steps end within a rollout of 64, fewer than a window in the first";
  const TrainSummary resumed = crashed_and_resumed(c, crashed);
  ASSERT_EQ(resumed.log.size(), full.log.size());
  for (std::size_t i = 0; i < full.log.size(); ++i)
    EXPECT_TRUE(same_or_both_nan(resumed.log[i].random_growth_success, full.log[i].random_growth_success))
        << "update " << i + 1;
  fs::remove_all(full_dir), fs::remove_all(crashed);
}

// A directory without config.json is named as not a run directory (it used to read "checkpoint file
// missing"); one with a damaged config.json says so.
TEST(Train, LoadTrainConfigNamesWhatIsWrongWithTheDirectory) {
  const std::string dir = fresh_dir("no_config");
  fs::create_directories(dir);
  auto message_of = [&] {
    try {
      load_train_config(dir);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message_of().find("has no config.json"), std::string::npos) << message_of();
  std::ofstream(dir + "/config.json") << "{\"n_epochs\": \"ten\"}";
  EXPECT_NE(message_of().find("is not a training config"), std::string::npos) << message_of();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cubeswarm::ppo
