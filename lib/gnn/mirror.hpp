#pragma once
// A policy network's mirror image: the same policy for the mirrored world.
#include "gnn/policy_net.hpp"

namespace cubeswarm::gnn {

/// The network M(f) of a cnn or rot network f for pivot2d on the square lattice, such that on every
/// ensemble E, with μ(x, y) = (−x, y) (graph::apply_symmetry(4, ·)) and cube order kept,
///   logits_{M(f)}(E)_i = P · logits_f(μE)_i,   value_{M(f)}(E) = value_f(μE),
/// P swapping ccw and cw (a mirror turns one pivot sense into the other). Derived from the tied
/// coefficients alone: every k×k layer's W_t becomes W_{mirror(t)} (t an offset, or a rotation orbit,
/// and mirror(t) the group of its mirror images (−dx, dy): OffsetOrbits::mirror_orbit), biases and the
/// value head stay, and the action head's two columns are exchanged. h⁰ (presence, memory, runs sorted
/// longest first) is mirror invariant. The cnn family has no mirror tying, so seeds of one setting
/// learn policies of either handedness (a line is built walking clockwise or counter-clockwise);
/// mirroring one makes their handedness agree. mr networks (mirror-tied) and other swarms or lattices are
/// refused with std::invalid_argument.
PolicyNet mirrored(const PolicyNetImpl& net);

}  // namespace cubeswarm::gnn
