#include "env/start_distribution.hpp"

#include <gtest/gtest.h>

#include <map>

namespace cubeswarm::env {
namespace {

TEST(StartDistribution, DrawsFollowTheShareAndTheWeights) {
  const StartDistribution d{0.25, {1, 4, 16}, {1, 0, 3}};
  Rng rng(7);
  std::map<int, int> counts;
  const int draws = 40000;
  for (int i = 0; i < draws; ++i) ++counts[d.draw(rng)];
  EXPECT_NEAR(counts[0] / double(draws), 0.25, 0.01);
  EXPECT_NEAR(counts[1] / double(draws), 0.75 * 0.25, 0.01);
  EXPECT_EQ(counts[4], 0) << "a level of weight 0 was drawn";
  EXPECT_NEAR(counts[16] / double(draws), 0.75 * 0.75, 0.01);
}

TEST(StartDistribution, SingleComponentsConsumeNoRandomness) {
  Rng a(3), b(3);
  EXPECT_EQ(StartDistribution::random_growth().draw(a), 0);
  EXPECT_EQ(StartDistribution::perturbed(5).draw(a), 5);
  EXPECT_EQ(a(), b());
  EXPECT_EQ(StartDistribution::perturbed(5).single_perturbation(), 5);
  EXPECT_EQ(StartDistribution::random_growth().single_perturbation(), 0);
  EXPECT_EQ((StartDistribution{0.5, {5}, {1}}).single_perturbation(), 0);
}

TEST(StartDistribution, TextRoundTripsExactly) {
  const StartDistribution d{0.1 + 0.2, {1, 2, 4}, {1.0 / 3, 0.05, 2.0 / 7}};
  EXPECT_EQ(StartDistribution::from_text(d.to_text()), d);
  EXPECT_EQ(StartDistribution::from_text(StartDistribution::random_growth().to_text()), StartDistribution::random_growth());
  EXPECT_THROW(StartDistribution::from_text("0.5 2 1"), std::invalid_argument);
  EXPECT_THROW(StartDistribution::from_text("0.5 1 1 x"), std::invalid_argument);
}

TEST(StartDistribution, InvalidDistributionsAreRefused) {
  EXPECT_THROW((StartDistribution{1.5, {}, {}}).validate(), std::invalid_argument);
  EXPECT_THROW((StartDistribution{0.5, {1}, {}}).validate(), std::invalid_argument);
  EXPECT_THROW((StartDistribution{0.5, {0}, {1}}).validate(), std::invalid_argument);
  EXPECT_THROW((StartDistribution{0.5, {1, 2}, {0, 0}}).validate(), std::invalid_argument);
  EXPECT_NO_THROW((StartDistribution{1, {}, {}}).validate());
}

TEST(StartDistribution, EpisodesStartWhereTheDrawSays) {
  const Target line = builtin_target("line");
  Environment episode(line);
  Rng rng(11);
  const StartDistribution d{0.5, {1}, {1}, 3};
  int perturbed = 0;
  for (int i = 0; i < 200; ++i) {
    const int m = start_episode(episode, d, rng, true);
    ASSERT_FALSE(episode.terminated());
    if (m == 1) {
      ++perturbed;
      EXPECT_EQ(episode.overlap(), line.size() - 1) << "one move from the line keeps all but one cube";
      EXPECT_EQ(episode.max_steps(), 3) << "steps_per_move · m";
    } else {
      EXPECT_EQ(episode.max_steps(), line.max_steps) << "random growth keeps S_max";
    }
  }
  EXPECT_GT(perturbed, 60);
  EXPECT_LT(perturbed, 140);
}

TEST(StartDistribution, ShortEpisodesTruncateAtTheirLimitAndResumeWithIt) {
  const Target line = builtin_target("line");
  Environment episode(line);
  Rng rng(2);
  start_episode(episode, StartDistribution{0, {2}, {1}, 2}, rng, true);  // ends after 2 · 2 steps
  const std::vector<graph::Cell> start = episode.ensemble().positions();
  Environment resumed(line);
  resumed.resume(start, 1, episode.max_steps());
  EXPECT_EQ(resumed.max_steps(), 4);
  StepResult last;
  int steps = 0;
  while (!resumed.done()) {
    int action = 0;
    while (!resumed.legal_mask()[action]) ++action;
    last = resumed.step(action);
    ++steps;
  }
  EXPECT_TRUE(last.terminated || (last.truncated && steps == 3));
  resumed.reset(start);
  EXPECT_EQ(resumed.max_steps(), line.max_steps) << "a reset restores S_max";
}

}  // namespace
}  // namespace cubeswarm::env
