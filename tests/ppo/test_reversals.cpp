#include "ppo/reversals.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "env/moves.hpp"
#include "env/random.hpp"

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
  label_revisits(buffer, env::pivot2d(), 1, reverse);
  ASSERT_EQ(reverse.size(), 5u);
  EXPECT_EQ(reverse[0], -1) << "the rollout's first step";
  EXPECT_EQ(reverse[1], back_action);
  EXPECT_EQ(reverse[2], env::action_of(first.cube, first.direction)) << "undoing the reversal is a reversal too";
  EXPECT_EQ(reverse[3], -1) << "after an illegal action";
  EXPECT_EQ(reverse[4], -1) << "an episode's first step";
}

// Longer windows, on random walks of two environments: every label leads back to one of the window's
// earlier configurations of its episode (as sets of cells), and every legal action that does is labelled,
// once. Window 1 labels what the move straight back labels.
TEST(Reversals, WindowsLabelEveryMoveBackToARecentConfiguration) {
  const int steps = 300, envs = 2, n = 6, window = 8;
  RolloutBuffer buffer(steps, envs, n, 2);
  std::vector<std::uint8_t> mask(2 * n, 1);
  std::vector<Ensemble> states(envs, Ensemble(std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0}}));
  env::Rng rng(11);
  for (int t = 0; t < steps; ++t)
    for (int e = 0; e < envs; ++e) {
      const bool start = t == 0 || env::uniform_below(rng, 60) == 0;
      const int i = buffer.index(t, e);
      buffer.store_observation(i, states[e], mask.data(), start);
      const std::vector<env::Move> moves = env::legal_moves(states[e], env::Connectivity::global());
      // Mostly a legal move (random walks on six cubes revisit often), sometimes an illegal action.
      const env::Move m = moves[env::uniform_below(rng, moves.size())];
      const bool illegal = env::uniform_below(rng, 10) == 0;
      const int action = illegal ? env::action_of(2, 0) : env::action_of(m.cube, m.direction);
      buffer.actions[i] = action;
      if (const auto move = env::legal_move(states[e], action, env::Connectivity::global())) env::apply(states[e], *move);
    }
  auto as_set = [](const Cell* cells, int count) {
    std::vector<Cell> v(cells, cells + count);
    std::sort(v.begin(), v.end());
    return v;
  };
  std::vector<std::int64_t> labels, straight_back;
  label_revisits(buffer, env::pivot2d(), window, labels);
  label_revisits(buffer, env::pivot2d(), 1, straight_back);
  int labelled = 0, beyond_straight_back = 0;
  for (int t = 0; t < steps; ++t)
    for (int e = 0; e < envs; ++e) {
      const int i = buffer.index(t, e);
      std::vector<std::vector<Cell>> recent;
      for (int back = 1; back <= window && back <= t; ++back) {
        if (buffer.episode_starts[buffer.index(t - back + 1, e)]) break;
        recent.push_back(as_set(buffer.positions(buffer.index(t - back, e)), n));
      }
      const Ensemble now(std::vector<Cell>(buffer.positions(i), buffer.positions(i) + n));
      std::vector<std::int64_t> expected;
      for (int a = 0; a < 2 * n; ++a)
        if (const auto m = env::legal_move(now, a, env::Connectivity::global())) {
          Ensemble next = now;
          env::apply(next, *m);
          const std::vector<Cell> cells = as_set(next.positions().data(), n);
          if (std::find(recent.begin(), recent.end(), cells) != recent.end()) expected.push_back(a);
        }
      std::vector<std::int64_t> got;
      const std::int64_t* row = labels.data() + std::size_t(i) * window;
      const std::int64_t* end = std::find(row, row + window, -1);  // labels first, then only −1
      ASSERT_EQ(std::count(end, row + window, -1), row + window - end);
      got.assign(row, end);
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, expected) << "step " << t << " environment " << e;
      labelled += !got.empty();
      beyond_straight_back += int(got.size()) > int(straight_back[i] >= 0);
      if (straight_back[i] >= 0) {
        EXPECT_NE(std::find(got.begin(), got.end(), straight_back[i]), got.end());
      }
    }
  EXPECT_GT(labelled, steps / 2);
  EXPECT_GT(beyond_straight_back, 10) << "the walks must revisit configurations further back";
}

}  // namespace
}  // namespace cubeswarm::ppo
