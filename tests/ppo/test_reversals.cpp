#include "ppo/reversals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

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
  const int slots = revisit_slots(1);
  ASSERT_EQ(reverse.size(), 5u * slots);
  EXPECT_EQ(reverse[0 * slots], -1) << "the rollout's first step";
  EXPECT_EQ(reverse[1 * slots], back_action);
  EXPECT_EQ(reverse[2 * slots], env::action_of(first.cube, first.direction)) << "undoing the reversal is a reversal too";
  EXPECT_EQ(reverse[3 * slots], -1) << "after an illegal action";
  EXPECT_EQ(reverse[4 * slots], -1) << "an episode's first step";
  EXPECT_EQ(std::count(reverse.begin(), reverse.end(), -1), 5 * slots - 2) << "one label at most per step here";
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
      const int slots = revisit_slots(window);
      const std::int64_t* row = labels.data() + std::size_t(i) * slots;
      const std::int64_t* end = std::find(row, row + slots, -1);  // labels first, then only −1
      ASSERT_EQ(std::count(end, row + slots, -1), row + slots - end);
      got.assign(row, end);
      std::sort(got.begin(), got.end());
      ASSERT_EQ(got, expected) << "step " << t << " environment " << e;
      labelled += !got.empty();
      beyond_straight_back += int(got.size()) > int(straight_back[std::size_t(i) * revisit_slots(1)] >= 0);
      if (const std::int64_t back = straight_back[std::size_t(i) * revisit_slots(1)]; back >= 0) {
        EXPECT_NE(std::find(got.begin(), got.end(), back), got.end());
      }
    }
  EXPECT_GT(labelled, steps / 2);
  EXPECT_GT(beyond_straight_back, 10) << "the walks must revisit configurations further back";
}

// A loop longer than the window: two cubes pivot out and back in turn, a closed walk of four moves, and
// the buffer marks its length at the step that closed it (RolloutBuffer::loop_lengths, as the shadow
// environments that end on revisits set it). With window 1 the window labels only the moves back to the
// previous configuration; with the mark every move of the loop is labelled too, and nothing else changes.
// A loop that began before the rollout's first step is labelled from the rollout's first step on.
TEST(Reversals, LabelEveryMoveOfALoopThatEndedTheEpisode) {
  const Ensemble start(std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}});
  const auto global = env::Connectivity::global();
  auto move_to = [&](const Ensemble& from, int cube, Cell to) -> std::optional<env::Move> {
    for (int d = 0; d < 2; ++d)
      if (const auto m = env::legal_move(from, env::action_of(cube, d), global); m && m->to == to) return m;
    return std::nullopt;
  };
  // The first such pair of moves: a out, b out, a back, b back.
  std::vector<env::Move> walk;
  for (const env::Move& a : env::legal_moves(start, global)) {
    Ensemble s1 = start;
    env::apply(s1, a);
    for (const env::Move& b : env::legal_moves(s1, global)) {
      if (b.cube == a.cube || !walk.empty()) continue;
      Ensemble s2 = s1;
      env::apply(s2, b);
      const auto a_back = move_to(s2, a.cube, a.from);
      if (!a_back) continue;
      Ensemble s3 = s2;
      env::apply(s3, *a_back);
      if (const auto b_back = move_to(s3, b.cube, b.from)) walk = {a, b, *a_back, *b_back};
    }
  }
  ASSERT_EQ(walk.size(), 4u) << "no closed walk of two cubes from the start";
  RolloutBuffer buffer(4, 1, 5, 2);
  std::vector<std::uint8_t> mask(10, 1);
  Ensemble state = start;
  for (int t = 0; t < 4; ++t) {
    buffer.store_observation(t, state, mask.data(), t == 0);
    buffer.actions[t] = env::action_of(walk[t].cube, walk[t].direction);
    env::apply(state, walk[t]);
  }
  ASSERT_EQ(state.positions(), start.positions()) << "the walk is closed";
  const std::size_t slots = std::size_t(revisit_slots(1));
  auto labels_with_loop = [&](int length) {
    std::fill(buffer.loop_lengths.begin(), buffer.loop_lengths.end(), 0);
    buffer.loop_lengths[3] = length;
    std::vector<std::int64_t> labels;
    label_revisits(buffer, env::pivot2d(), 1, labels);
    return labels;
  };
  const std::vector<std::int64_t> unmarked = labels_with_loop(0), whole = labels_with_loop(4),
                                  half = labels_with_loop(2), longer = labels_with_loop(6);
  EXPECT_EQ(longer, whole) << "a loop begun before the rollout: labelled from its first step";
  for (int t = 0; t < 4; ++t) {
    auto row = [&](const std::vector<std::int64_t>& labels) {
      return std::vector<std::int64_t>(labels.begin() + t * slots, labels.begin() + (t + 1) * slots);
    };
    const std::vector<std::int64_t> before = row(unmarked), loop = row(whole), second_half = row(half);
    const std::int64_t own = buffer.actions[t];
    EXPECT_EQ(std::count(before.begin(), before.end(), own), 0) << "step " << t << ": no move of it goes straight back";
    EXPECT_EQ(std::count(loop.begin(), loop.end(), own), 1) << "step " << t;
    EXPECT_EQ(std::count(loop.begin(), loop.end(), -1), std::count(before.begin(), before.end(), -1) - 1) << "step " << t;
    EXPECT_EQ(second_half, t >= 2 ? loop : before) << "step " << t << ": a loop of 2 is the last two moves";
  }
}

}  // namespace
}  // namespace cubeswarm::ppo
