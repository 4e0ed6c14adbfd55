#include "ppo/start_curriculum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace cubeswarm::ppo {
namespace {

CurriculumSettings settings() {
  CurriculumSettings s;
  s.max_moves = 8;  // levels 1, 2, 4, 8
  s.window = 10;
  s.floor = 0.05;
  s.random_min = 0.1;
  s.random_max = 0.9;
  return s;
}

double share(const env::StartDistribution& d, std::size_t k) {
  return d.weights[k] / std::accumulate(d.weights.begin(), d.weights.end(), 0.0);
}

TEST(StartCurriculum, BeforeAnySuccessEverythingStartsOneMoveAway) {
  const StartCurriculum c(settings());
  EXPECT_EQ(c.levels(), (std::vector<int>{1, 2, 4, 8}));
  const env::StartDistribution d = c.distribution();
  EXPECT_EQ(d.random_growth_share, 0);
  EXPECT_EQ(d.moves, c.levels());
  EXPECT_DOUBLE_EQ(d.weights[0], 1.05);
  for (std::size_t k = 1; k < 4; ++k) EXPECT_DOUBLE_EQ(d.weights[k], 0.05);
}

TEST(StartCurriculum, MassFollowsTheFrontierAsLevelsAreMastered) {
  StartCurriculum c(settings());
  for (int i = 0; i < 10; ++i) c.record(1, true);  // level 1 mastered
  for (int i = 0; i < 10; ++i) c.record(2, i < 5);  // level 2 half solved
  env::StartDistribution d = c.distribution();
  // w = ε + p_{k-1}(1 - p_k): 0.05, 0.05 + 0.5, 0.05 + 0.5, 0.05
  EXPECT_DOUBLE_EQ(d.weights[0], 0.05);
  EXPECT_DOUBLE_EQ(d.weights[1], 0.55);
  EXPECT_DOUBLE_EQ(d.weights[2], 0.55);
  EXPECT_DOUBLE_EQ(d.weights[3], 0.05);
  // ρ = ρ_min + (ρ_max − ρ_min) · mean p = 0.1 + 0.8 · 1.5 / 4
  EXPECT_DOUBLE_EQ(d.random_growth_share, 0.1 + 0.8 * 1.5 / 4);
  // Level 2 mastered too: the frontier moves to 4, and random growth rises.
  for (int i = 0; i < 10; ++i) c.record(2, true);
  const env::StartDistribution next = c.distribution();
  EXPECT_GT(share(next, 2), share(d, 2));
  EXPECT_LT(share(next, 1), share(d, 1));
  EXPECT_GT(next.random_growth_share, d.random_growth_share);
}

// Gated: w_k = p_{k−1}(ε + 1 − p_k). Nothing beyond level 1 before its successes; a mastered level keeps ε
// only while its predecessor stays mastered; the frontier's successor is probed in proportion to the frontier.
TEST(StartCurriculum, GatedLevelsWaitForTheirPredecessorsSuccesses) {
  CurriculumSettings s = settings();
  s.gated = true;
  StartCurriculum c(s);
  const env::StartDistribution first = c.distribution();
  EXPECT_DOUBLE_EQ(first.weights[0], 1.05);
  for (std::size_t k = 1; k < 4; ++k) EXPECT_EQ(first.weights[k], 0) << k;
  for (int i = 0; i < 10; ++i) c.record(1, true);   // level 1 mastered
  for (int i = 0; i < 10; ++i) c.record(2, i < 5);  // level 2 half solved
  const env::StartDistribution d = c.distribution();
  EXPECT_NEAR(d.weights[0], 0.05, 1e-12);        // 1 · (ε + 1 − 1)
  EXPECT_NEAR(d.weights[1], 1.05 - 0.5, 1e-12);  // 1 · (ε + 1 − 0.5)
  EXPECT_NEAR(d.weights[2], 0.5 * 1.05, 1e-12);  // 0.5 · (ε + 1 − 0)
  EXPECT_EQ(d.weights[3], 0);                  // level 4 has no success yet
  EXPECT_DOUBLE_EQ(d.random_growth_share, 0.1 + 0.8 * 1.5 / 4);  // as ungated
}

TEST(StartCurriculum, EstimatesUseTheLastWindowOnly) {
  StartCurriculum c(settings());
  EXPECT_FALSE(c.level_played(0));
  EXPECT_EQ(c.level_success(0), 0) << "an unplayed level is weighted as unsolved";
  for (int i = 0; i < 10; ++i) c.record(1, false);
  EXPECT_TRUE(c.level_played(0));
  EXPECT_EQ(c.level_success(0), 0);
  for (int i = 0; i < 7; ++i) c.record(1, true);  // the last 10: 3 failures, 7 successes
  EXPECT_DOUBLE_EQ(c.level_success(0), 0.7);
  c.record(3, true);  // not a level: ignored
  EXPECT_TRUE(std::isnan(c.random_growth_success()));
  c.record(0, true);  // one success of a window of 10: not yet mastered
  EXPECT_DOUBLE_EQ(c.random_growth_success(), 0.1);
  EXPECT_EQ(c.level_success(1), 0);
  EXPECT_FALSE(c.level_played(1));
}

TEST(StartCurriculum, RandomGrowthStaysOnceAnythingIsLearnedAndTheSwitchIsGradual) {
  StartCurriculum c(settings());
  double last = c.distribution().random_growth_share;
  EXPECT_EQ(last, 0);
  // Mastering all levels one success at a time never jumps the random share by more than one step's worth.
  for (int level : {1, 2, 4, 8})
    for (int i = 0; i < 10; ++i) {
      c.record(level, true);
      const double share = c.distribution().random_growth_share;
      EXPECT_GE(share, 0.1);
      EXPECT_GE(share, last);
      EXPECT_LE(share - last, 0.1 + 0.8 / 40 + 1e-12);  // ρ_min at the first success, then 0.8 / (4 · 10) each
      last = share;
    }
  EXPECT_DOUBLE_EQ(last, 0.9);
}

TEST(StartCurriculum, StateRoundTripsAndRefusesOtherSettings) {
  StartCurriculum c(settings());
  for (int i = 0; i < 13; ++i) c.record(1 << (i % 4), i % 3 == 0);
  c.record(0, false);
  StartCurriculum d(settings());
  d.load_state(c.save_state());
  EXPECT_EQ(d.save_state(), c.save_state());
  EXPECT_EQ(d.distribution(), c.distribution());
  CurriculumSettings other = settings();
  other.window = 5;
  StartCurriculum e(other);
  EXPECT_THROW(e.load_state(c.save_state()), std::invalid_argument);
  EXPECT_THROW(d.load_state("cubeswarm-curriculum-v1 4 10\n0 2 1x\n"), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::ppo
