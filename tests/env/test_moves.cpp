#include "env/moves.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>

#include "env/reference_rules.hpp"
#include "support/random_cells.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;
using graph::Ensemble;
using testing::random_connected_cells;
using testing::reference_move;
using testing::reference_offset;
using testing::reference_rows;

std::vector<Cell> cells_of_row(const testing::ReferenceRow& row) {
  std::vector<Cell> cells{{0, 0}};
  for (int k : row.occupied) cells.push_back(reference_offset(k));
  return cells;
}

TEST(Moves, SurroundingBitsFollowTheSpecNumbering) {
  for (int k = 0; k < 24; ++k) {
    EXPECT_EQ(surrounding_offset(k), reference_offset(k)) << k;
    EXPECT_EQ(surrounding_bit(reference_offset(k)), k);
  }
}

TEST(Moves, TableMatchesTheSpecInOrderOfTrial) {
  for (int d = 0; d < 2; ++d)
    for (int j = 0; j < 8; ++j) {
      const Manoeuvre& m = manoeuvres(d)[j];
      const testing::ReferenceRow& r = reference_rows()[d * 8 + j];
      EXPECT_EQ(m.row, r.row);
      EXPECT_EQ(int(m.direction), r.direction);
      EXPECT_EQ(m.displacement, r.displacement);
    }
}

// Each row alone: the cube plus the row's occupied cells moves by the row's displacement; adding any
// must-be-empty cell or removing any must-be-occupied cell stops that row from fitting.
TEST(Moves, EveryManoeuvreRowInIsolation) {
  for (const testing::ReferenceRow& r : reference_rows()) {
    SCOPED_TRACE("row " + std::to_string(r.row));
    const std::vector<Cell> cells = cells_of_row(r);
    const Ensemble ens(cells);
    const std::optional<Move> move = legal_move(ens, action_of(0, r.direction), Connectivity::global());
    ASSERT_TRUE(move.has_value());
    EXPECT_EQ(move->to, r.displacement);
    EXPECT_EQ(first_fitting_manoeuvre(surrounding_word(ens, 0), r.direction)->row, r.row);
    for (int k : r.empty) {
      std::vector<Cell> blocked = cells;
      blocked.push_back(reference_offset(k));
      const Manoeuvre* m = first_fitting_manoeuvre(surrounding_word(Ensemble(blocked), 0), r.direction);
      EXPECT_TRUE(m == nullptr || m->row != r.row) << "cell " << k << " occupied";
    }
    for (int k : r.occupied) {
      std::vector<Cell> missing = cells;
      missing.erase(std::find(missing.begin(), missing.end(), reference_offset(k)));
      const Manoeuvre* m = first_fitting_manoeuvre(surrounding_word(Ensemble(missing), 0), r.direction);
      EXPECT_TRUE(m == nullptr || m->row != r.row) << "cell " << k << " empty";
    }
  }
}

// First fit: over all 2^24 surroundings the chosen manoeuvre is the first fitting one in the order of
// trial. (The table's rows of one direction turn out to be mutually exclusive, which this also counts.)
TEST(Moves, FirstFitOverAllSurroundings) {
  long long multiple = 0, mismatches = 0;
  for (std::uint32_t word = 0; word < (1u << 24); ++word) {
    for (int d = 0; d < 2; ++d) {
      const Manoeuvre* expected = nullptr;
      int fitting = 0;
      for (const Manoeuvre& m : manoeuvres(d))
        if ((word & m.occupied) == m.occupied && (word & m.empty) == 0) {
          if (!expected) expected = &m;
          ++fitting;
        }
      multiple += fitting > 1;
      mismatches += first_fitting_manoeuvre(word, d) != expected;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(multiple, 0) << "rows of one direction are exclusive in SPEC §2's table";
}

TEST(Moves, CutVertexCannotMove) {
  // A line of three: the middle cube is a cut vertex; the ends pivot around it.
  const Ensemble ens({{0, 0}, {1, 0}, {2, 0}});
  EXPECT_FALSE(legal_move(ens, action_of(1, 0), Connectivity::global()));
  EXPECT_FALSE(legal_move(ens, action_of(1, 1), Connectivity::global()));
  const std::optional<Move> m = legal_move(ens, action_of(0, kCounterClockwise), Connectivity::global());
  ASSERT_TRUE(m);  // row 11: only cell 12 (its right neighbour) occupied, so a 180° pivot to (+1, -1)
  EXPECT_EQ(m->to, (Cell{1, -1}));
}

TEST(Moves, SingleCubeHasNoMove) {
  const Ensemble ens({{0, 0}});
  EXPECT_EQ(LegalMoves().compute(ens, Connectivity::global()), std::vector<std::uint8_t>({0, 0}));
}

std::vector<std::uint8_t> reference_mask(const std::vector<Cell>& cells, int radius) {
  std::vector<std::uint8_t> mask;
  for (int i = 0; i < int(cells.size()); ++i)
    for (int d = 0; d < 2; ++d) mask.push_back(reference_move(cells, i, d, radius).has_value());
  return mask;
}

TEST(Moves, MaskEqualsBruteForceOnRandomEnsembles) {
  std::mt19937_64 rng(11);
  LegalMoves legal;
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 2 + int(rng() % 199);
    const std::vector<Cell> cells = random_connected_cells(n, rng);
    const Ensemble ens(cells);
    ASSERT_EQ(legal.compute(ens, Connectivity::global()), reference_mask(cells, -1)) << "n=" << n;
    const int radius = 1 + int(rng() % 4);
    ASSERT_EQ(legal.compute(ens, Connectivity::local(radius)), reference_mask(cells, radius))
        << "n=" << n << " radius=" << radius;
    for (int a = 0; a < 2 * n; a += 1 + int(rng() % 5)) {  // single checks and destinations too
      const std::optional<Move> m = legal_move(ens, a, Connectivity::global());
      const std::optional<Cell> ref = reference_move(cells, a / 2, a % 2, -1);
      ASSERT_EQ(m.has_value(), ref.has_value());
      if (m) {
        EXPECT_EQ(m->to, *ref);
      }
    }
  }
}

TEST(Moves, LocalCheckIsStricterThanGlobal) {
  std::mt19937_64 rng(5);
  LegalMoves legal;
  long long stricter = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const std::vector<Cell> cells = random_connected_cells(5 + int(rng() % 60), rng);
    const Ensemble ens(cells);
    const std::vector<std::uint8_t> global = legal.compute(ens, Connectivity::global());
    for (int r = 1; r <= 3; ++r) {
      const std::vector<std::uint8_t> local = legal.compute(ens, Connectivity::local(r));
      for (std::size_t a = 0; a < global.size(); ++a) {
        ASSERT_LE(local[a], global[a]);
        stricter += global[a] && !local[a];
      }
    }
    // A window covering everything is the global check.
    EXPECT_EQ(legal.compute(ens, Connectivity::local(int(cells.size()))), global);
  }
  EXPECT_GT(stricter, 0);
}

TEST(Moves, RingSideIsGloballyButNotLocallyRemovable) {
  std::vector<Cell> ring;  // border of a 5×5 square
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 5; ++y)
      if (x == 0 || y == 0 || x == 4 || y == 4) ring.push_back({x, y});
  const Ensemble ens(ring);
  const int bottom_middle = ens.cube_at({2, 0});
  EXPECT_TRUE(graph::removable(ens, bottom_middle));
  EXPECT_FALSE(graph::locally_removable(ens, bottom_middle, 1));
  EXPECT_TRUE(graph::locally_removable(ens, bottom_middle, 4));
}

using MoveKey = std::tuple<int, int, int, int>;  // cube, direction, x, y
std::set<MoveKey> move_set(const std::vector<Cell>& cells, int symmetry) {
  std::vector<Cell> image;
  for (Cell c : cells) image.push_back(graph::apply_symmetry(symmetry, c));
  std::set<MoveKey> out;
  for (const Move& m : legal_moves(Ensemble(image), Connectivity::global())) out.insert({m.cube, m.direction, m.to.x, m.to.y});
  return out;
}

// Rotating a configuration rotates every legal move and keeps its direction; a mirror image mirrors it
// and swaps ccw/cw.
TEST(Moves, RulesAreEquivariantUnderTheEightSymmetries) {
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::vector<Cell> cells = random_connected_cells(2 + int(rng() % 25), rng);
    const std::set<MoveKey> original = move_set(cells, 0);
    for (int s = 1; s < graph::kNumSymmetries; ++s) {
      std::set<MoveKey> expected;
      for (const auto& [cube, d, x, y] : original) {
        const Cell to = graph::apply_symmetry(s, {x, y});
        expected.insert({cube, graph::is_mirror(s) ? 1 - d : d, to.x, to.y});
      }
      ASSERT_EQ(move_set(cells, s), expected) << "trial " << trial << " symmetry " << s;
    }
  }
}

// Every legal move (global check) has a legal inverse: the same cube can move straight back.
TEST(Moves, EveryLegalMoveIsReversible) {
  std::mt19937_64 rng(77);
  long long checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::vector<Cell> cells = random_connected_cells(2 + int(rng() % 40), rng);
    const Ensemble start(cells);
    for (const Move& m : legal_moves(start, Connectivity::global())) {
      Ensemble after = start;
      apply(after, m);
      bool back = false;
      for (int d = 0; d < 2; ++d) {
        const std::optional<Move> inverse = legal_move(after, action_of(m.cube, d), Connectivity::global());
        back |= inverse && inverse->to == m.from;
      }
      ASSERT_TRUE(back) << "cube " << m.cube << " to (" << m.to.x << ", " << m.to.y << ") in trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(Moves, LegalMovesAreSortedWithDestinations) {
  const Ensemble ens({{0, 0}, {1, 0}, {2, 0}});
  const std::vector<Move> moves = legal_moves(ens, Connectivity::global());
  ASSERT_EQ(moves.size(), 4u);
  EXPECT_EQ(moves[0].cube, 0);
  EXPECT_EQ(moves[0].direction, 0);
  EXPECT_EQ(moves[3].cube, 2);
  EXPECT_EQ(moves[3].direction, 1);
  for (const Move& m : moves) EXPECT_EQ(graph::chebyshev(m.from, m.to), 1);
}

TEST(Moves, OutOfRangeActionThrows) {
  const Ensemble ens({{0, 0}, {1, 0}});
  EXPECT_THROW(legal_move(ens, 4, Connectivity::global()), std::invalid_argument);
  EXPECT_THROW(legal_move(ens, -1, Connectivity::global()), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::env
