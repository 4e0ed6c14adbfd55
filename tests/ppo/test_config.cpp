#include "ppo/config.hpp"

#include <gtest/gtest.h>

#include "env/target.hpp"

namespace cubeswarm::ppo {
namespace {

// MaskablePPO's defaults, but for the measured changes of docs/ppo.md ("Choosing the defaults"): the
// 2048-step rollout split over 16 environments, the learning rate annealed, the adaptive curriculum and
// the imitation loss on.
TEST(TrainConfig, DefaultsAreMaskablePposButForTheMeasuredChanges) {
  const TrainConfig c;
  EXPECT_EQ(c.n_steps * c.num_envs, 2048);
  EXPECT_EQ(c.num_envs, 16);
  EXPECT_TRUE(c.anneal_lr);
  EXPECT_TRUE(c.curriculum);
  EXPECT_DOUBLE_EQ(c.imitation_coef, 0.1);
  EXPECT_EQ(c.imitation_greedy_rows, 0);
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.n_epochs, 10);
  EXPECT_DOUBLE_EQ(c.learning_rate, 3e-4);
  EXPECT_DOUBLE_EQ(c.gamma, 0.99);
  EXPECT_DOUBLE_EQ(c.gae_lambda, 0.95);
  EXPECT_DOUBLE_EQ(c.clip_range, 0.2);
  EXPECT_DOUBLE_EQ(c.ent_coef, 0.0);
  EXPECT_DOUBLE_EQ(c.vf_coef, 0.5);
  EXPECT_DOUBLE_EQ(c.max_grad_norm, 0.5);
  EXPECT_DOUBLE_EQ(c.adam_eps, 1e-5);
  EXPECT_NO_THROW(validate(c));
}

TEST(TrainConfig, JsonRoundTripAndPartialInput) {
  TrainConfig c;
  c.target = "chair";
  c.model.family = "rot";
  c.seed = 7;
  const TrainConfig back = train_config_from_json(to_json(c));
  EXPECT_EQ(to_json(back), to_json(c));
  const TrainConfig partial = train_config_from_json({{"n_steps", 512}, {"target", "table"}});
  EXPECT_EQ(partial.n_steps, 512);
  EXPECT_EQ(partial.target, "table");
  EXPECT_EQ(partial.batch_size, 64);
}

TEST(TrainConfig, RejectsUnknownKeysAndBadValues) {
  try {
    train_config_from_json({{"n_step", 512}});
    FAIL() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n_step"), std::string::npos);
  }
  EXPECT_THROW(train_config_from_json({{"n_steps", "many"}}), std::invalid_argument);
  TrainConfig c;
  c.path = "sparse";
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = TrainConfig{};
  c.batch_size = 10000;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = TrainConfig{};
  c.model.family = "mr";
  c.model.kernel = 3;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = TrainConfig{};  // n_steps · num_envs beyond int (found by the fuzzer: signed overflow)
  c.n_steps = 1306452608;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// The curriculum's levels reach 4096 random moves (random growth's distance at 25 cubes), each a power of two.
TEST(TrainConfig, CurriculumMaxIsAPowerOfTwoUpTo4096) {
  TrainConfig c;
  for (int m : {1, 64, 4096}) {
    c.curriculum_max = m;
    EXPECT_NO_THROW(validate(c)) << m;
  }
  for (int m : {0, 48, 8192}) {
    c.curriculum_max = m;
    EXPECT_THROW(validate(c), std::invalid_argument) << m;
  }
}

// The gated curriculum and the full-budget reward: off and unwritten by default, read back when on.
TEST(TrainConfig, CurriculumOptionsAreOffAndUnwrittenByDefault) {
  TrainConfig c;
  EXPECT_FALSE(c.curriculum_gated);
  EXPECT_FALSE(to_json(c).contains("curriculum_gated"));
  c.curriculum_gated = true;
  EXPECT_TRUE(train_config_from_json(to_json(c)).curriculum_gated);
  EXPECT_FALSE(c.curriculum_full_budget_reward);
  EXPECT_FALSE(to_json(c).contains("curriculum_full_budget_reward"));
  c.curriculum_full_budget_reward = true;
  EXPECT_TRUE(train_config_from_json(to_json(c)).curriculum_full_budget_reward);
}

// Training masks: global (SPEC §6) unless a radius is given; unwritten when global, -2 refused.
TEST(TrainConfig, MaskRadiusIsGlobalAndUnwrittenByDefault) {
  TrainConfig c;
  EXPECT_EQ(c.mask_radius, -1);
  EXPECT_FALSE(to_json(c).contains("mask_radius"));
  c.mask_radius = 3;
  EXPECT_EQ(train_config_from_json(to_json(c)).mask_radius, 3);
  c.mask_radius = -2;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// The planner as demonstrator: unwritten when "solver", kept beyond the solver's sizes, refused without
// shadow rows, for other swarms and for a range of sizes.
TEST(TrainConfig, ImitationSourcePlanner) {
  TrainConfig c;
  EXPECT_EQ(c.imitation_source, "solver");
  EXPECT_FALSE(to_json(c).contains("imitation_source"));
  c.imitation_source = "oracle";
  EXPECT_THROW(validate(c), std::invalid_argument);
  c.imitation_source = "planner";
  EXPECT_THROW(validate(c), std::invalid_argument) << "no imitation_greedy_rows";
  c.imitation_greedy_rows = 16;
  EXPECT_NO_THROW(validate(c));
  EXPECT_EQ(to_json(c).at("imitation_source"), "planner");
  EXPECT_EQ(train_config_from_json(to_json(c)).imitation_source, "planner");
  const TrainConfig at25 = with_target_budget(c, env::resolve_target("line:25"));
  EXPECT_DOUBLE_EQ(at25.imitation_coef, c.imitation_coef);
  EXPECT_EQ(at25.imitation_greedy_rows, 16);
  TrainConfig solver = c;
  solver.imitation_source = "solver";
  EXPECT_EQ(with_target_budget(solver, env::resolve_target("line:25")).imitation_greedy_rows, 0);
  EXPECT_THROW(with_target_budget(c, env::resolve_targets("line:9-12")), std::invalid_argument);
  TrainConfig revisits = c;
  revisits.imitation_source = "planner-revisits";
  EXPECT_THROW(validate(revisits), std::invalid_argument) << "no greedy_revisit_rows";
  revisits.greedy_revisit_rows = 16;
  EXPECT_NO_THROW(validate(revisits));
  EXPECT_EQ(train_config_from_json(to_json(revisits)).imitation_source, "planner-revisits");
  TrainConfig sliding = c;
  set_swarm(sliding, "slide2d");
  EXPECT_THROW(validate(sliding), std::invalid_argument);
}

// Numbers that do not fit their field used to be read as other numbers (tests/fuzz/regressions/train_config).
TEST(TrainConfig, RejectsNumbersThatDoNotFitTheirField) {
  for (const char* bad : {R"({"n_steps": 2.5})", R"({"num_envs": 1e300})", R"({"n_steps": 4294967424})",
                          R"({"seed": -1})", R"({"seed": 1.0})", R"({"total_steps": 18446744073709551615})",
                          R"({"episode_steps": -2147483649})"})
    EXPECT_THROW(train_config_from_json(nlohmann::json::parse(bad)), std::invalid_argument) << bad;
  const TrainConfig big = train_config_from_json(nlohmann::json::parse(R"({"seed": 18446744073709551615, "learning_rate": 1,
                                                                          "total_steps": 9223372036854775807})"));
  EXPECT_EQ(big.seed, 18446744073709551615u);
  EXPECT_EQ(big.learning_rate, 1.0);
  EXPECT_EQ(big.total_steps, 9223372036854775807);
}

}  // namespace
}  // namespace cubeswarm::ppo
