#pragma once
// Symmetry checks of a policy under the 8 symmetries of the square, and of an extractor under any
// lattice's symmetries (as escnn's check_equivariance).
#include <array>
#include <vector>

#include "graph/cell.hpp"
#include "graph/ensemble.hpp"
#include "graph/lattice.hpp"
#include "gnn/stencil_conv.hpp"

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

/// Runs the extractor `layers` (gnn::extract_features, double precision as given by the layers) on the
/// ensemble and on its images under every symmetry s of `lattice` (cube order kept, one batch) and
/// returns, per s, max |h_s - expected_s| over cubes and channels, where expected_s is h for a rotation
/// and, for a reflection, h with the two output blocks x, y exchanged (layers ending in a mirror-pair
/// layer) or h itself (single-block layers). Exact (up to rounding) for rotation-tied layers under the
/// rotations, and for mirror-alternating ones under all symmetries.
std::vector<double> check_feature_equivariance(const std::vector<StencilConv>& layers, const graph::Ensemble& ensemble,
                                               const graph::Lattice& lattice);

}  // namespace cubeswarm::gnn
