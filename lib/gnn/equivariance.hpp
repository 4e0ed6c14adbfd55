#pragma once
// Symmetry checks of a policy under the 8 symmetries of the square (as escnn's check_equivariance).
#include <array>

#include "graph/cell.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::gnn {

class PolicyNetImpl;

/// Max absolute errors per symmetry s (graph::apply_symmetry numbering; s = 0 is the identity).
struct SymmetryErrors {
  std::array<double, graph::kNumSymmetries> logits{};  // max_i |logits_s[i] - expected_s[i]|
  std::array<double, graph::kNumSymmetries> value{};   // |value_s - value|
  double max_rotation() const;  // over s = 1..3, logits and value
  double max_mirror() const;    // over s = 4..7, logits and value
};

/// Runs `net` on the ensemble and on its 8 images (cube order kept, one batch) and compares each with
/// the expected transformation: a rotation keeps every cube's (ccw, cw) logits; a mirror swaps them;
/// the value is invariant. Exact (up to rounding) for rot and mr (mirrors only for mr, variant exact).
SymmetryErrors check_equivariance(PolicyNetImpl& net, const graph::Ensemble& ensemble);

}  // namespace cubeswarm::gnn
