#include "ppo/reversals.hpp"

#include <gtest/gtest.h>

#include "env/moves.hpp"

namespace cubeswarm::ppo {
namespace {

using graph::Cell;
using graph::Ensemble;

// One environment over five steps: a legal move, its reversal, an illegal action (nothing moves), a
// legal move, and a new episode. Labels: the move straight back after each legal move in the same
// episode, nothing after the illegal action, nothing at an episode's or the rollout's first step.
TEST(Reversals, LabelTheMoveStraightBackWithinAnEpisode) {
  const std::vector<Cell> line = {{0, 0}, {1, 0}, {2, 0}};
  RolloutBuffer buffer(5, 1, 3, 2);
  std::vector<std::uint8_t> mask(6, 1);
  Ensemble state(line);
  const std::vector<env::Move> moves = env::legal_moves(state, env::Connectivity::global());
  ASSERT_FALSE(moves.empty());
  const env::Move first = moves.front();
  auto store = [&](int step, int action, bool start) {
    buffer.store_observation(step, state, mask.data(), start);
    buffer.actions[step] = action;
  };
  store(0, env::action_of(first.cube, first.direction), true);
  env::apply(state, first);
  // The inverse: the same cube, the direction that brings it back.
  int back_action = -1;
  for (int d = 0; d < 2; ++d)
    if (const auto m = env::legal_move(state, env::action_of(first.cube, d), env::Connectivity::global()); m && m->to == first.from)
      back_action = env::action_of(first.cube, d);
  ASSERT_GE(back_action, 0);
  store(1, back_action, false);
  env::apply(state, *env::legal_move(state, back_action, env::Connectivity::global()));
  ASSERT_EQ(state.positions(), line);
  // The middle cube of a line cannot move: an illegal action, nothing changes.
  ASSERT_FALSE(env::legal_move(state, env::action_of(1, 0), env::Connectivity::global()));
  store(2, env::action_of(1, 0), false);
  store(3, env::action_of(first.cube, first.direction), false);
  env::apply(state, first);
  store(4, 0, true);

  std::vector<std::int64_t> reverse;
  label_reversals(buffer, env::pivot2d(), reverse);
  ASSERT_EQ(reverse.size(), 5u);
  EXPECT_EQ(reverse[0], -1) << "the rollout's first step";
  EXPECT_EQ(reverse[1], back_action);
  EXPECT_EQ(reverse[2], env::action_of(first.cube, first.direction)) << "undoing the reversal is a reversal too";
  EXPECT_EQ(reverse[3], -1) << "after an illegal action";
  EXPECT_EQ(reverse[4], -1) << "an episode's first step";
}

}  // namespace
}  // namespace cubeswarm::ppo
