#pragma once
// Target shapes (SPEC §3): the four built-ins, user shapes from ASCII-art or JSON files, and the
// episode budgets that go with them.
#include <string>
#include <vector>

#include "env/swarm_model.hpp"
#include "graph/cell.hpp"

namespace cubeswarm::env {

/// A connected, non-empty target shape, translated so that its cells have min x = min y = min z = 0.
/// Cell order is the reading order of the source (ASCII: row by row from the top; JSON: as listed).
/// `swarm` is the kind of robot that builds it (env/swarm_model.hpp): every episode, mask, solver and
/// evaluation on this target follows that model's rules.
struct Target {
  std::string name;
  std::vector<graph::Cell> cells;
  int max_steps = 0;       // S_max of an episode
  long long train_steps = 0;  // the paper's training budget (environment steps)
  const SwarmModel* swarm = &pivot2d();
  int size() const { return int(cells.size()); }
};

/// Names of the built-in targets: line, table, chair, sunshield.
const std::vector<std::string>& builtin_target_names();
/// The ASCII art of a built-in (the same text as data/targets/NAME.txt). Throws std::invalid_argument.
const std::string& builtin_target_ascii(const std::string& name);
/// A built-in target with the paper's budgets (line 300 / 40 000; table, chair 800 / 100 000;
/// sunshield 2000 / 120 000). Throws std::invalid_argument for an unknown name.
Target builtin_target(const std::string& name);

/// S_max for a shape that is not a built-in: max(100·N, 4·N·D), D the largest side of its bounding box.
/// Why: from random-growth starts the moves grow with how far cubes must travel, about N·D/4 for a line
/// (the admissible lower bound of env/lower_bound.hpp averages 0.22·N² for line:N, N = 50…200) and far
/// less for compact shapes (85 for rect:10x10), so the limit stays at least ~18× the bound and never
/// decides success for a policy that converges; 100·N keeps small shapes at the built-ins' scale.
/// Training steps stay 100 000 (our choice; the paper only has the built-ins): set them per run.
int default_max_steps(const std::vector<graph::Cell>& cells);
inline constexpr long long kDefaultTrainSteps = 100000;
/// Largest generated target (line:N, rect:WxH, SHAPE*k).
inline constexpr int kMaxGeneratedCubes = 1000000;

/// A row of n cubes (n >= 3: fewer cubes have only one shape, so no start differs from the target).
Target line_target(int n);
/// A w×h block of cubes (w·h >= 3).
Target rect_target(int w, int h);
/// A W×H×D block of cubes for pivot3d (W·H·D >= 3), named box:WxHxD.
Target box_target(int w, int h, int d);
/// Every cube of `shape` as a k×k block (k×k×k on the cubic lattice; k >= 1), named NAME*k, with
/// budgets for the new shape.
Target scaled_target(const Target& shape, int k);

/// Parses ASCII art: '#' a cube, '.' or ' ' empty, row 0 at the top; trailing blank lines are ignored.
/// `source` names the text in error messages (a file name). Throws std::invalid_argument naming the
/// source, line and column of the problem (unexpected character, no cubes, a cube not face-connected to
/// the first one).
Target parse_ascii_target(const std::string& text, const std::string& name, const std::string& source);
/// Parses `{"cells": [[x, y], ...]}` (`[x, y, z]` for a swarm on the cubic lattice; any translation; an
/// optional "swarm" names the model the shape is for and must equal `swarm`); throws
/// std::invalid_argument naming the source and the offending element.
Target parse_json_target(const std::string& text, const std::string& name, const std::string& source,
                         const SwarmModel& swarm = pivot2d());

/// A target by name, the name it gets: a built-in name; "line:N"; "rect:WxH"; "box:WxHxD" (pivot3d);
/// "SPEC*k" (SPEC any of
/// these or a file, scaled by k); else a file (*.json as JSON, anything else as ASCII art) whose stem
/// becomes the name. The target is for `swarm`. Throws std::invalid_argument with a message saying which
/// and why.
Target resolve_target(const std::string& name_or_file, const SwarmModel& swarm = pivot2d());

/// What `train --target` takes: resolve_target's specs (one target) or a range of line sizes "line:A-B"
/// (3 <= A <= B, at most 1000 sizes): line:A, …, line:B. Throws std::invalid_argument.
std::vector<Target> resolve_targets(const std::string& spec, const SwarmModel& swarm = pivot2d());
/// The target of most cubes (the first of them); `targets` must not be empty.
const Target& largest_target(const std::vector<Target>& targets);

/// The ASCII art of a set of cells (row 0 = largest y), as parse_ascii_target reads it; cells off one
/// plane as one such block per layer from the largest z down, each headed "z = k".
std::string to_ascii(const std::vector<graph::Cell>& cells);

/// Translates cells so that min x = min y = 0 (order kept).
std::vector<graph::Cell> normalised(std::vector<graph::Cell> cells);

}  // namespace cubeswarm::env
