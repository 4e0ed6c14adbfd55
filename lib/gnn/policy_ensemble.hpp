#pragma once
// Several trained policy networks acting as one (a product of experts), on the graph path and
// incrementally.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gnn/graph_batch.hpp"
#include "gnn/local_inference.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::gnn {

class PolicyNetImpl;
struct PolicyOutput;

/// K member networks m = 1 … K acting for one swarm, as one policy:
///   logits_i = (1/K) Σ_m logits^m_i     [N, A]: cube i's actions (pivot2d: ccw, cw)
///   value_g  = (1/K) Σ_m value^m_g      [num_graphs]
/// Every action of a state shares each member's log-softmax normaliser, so the arg-max of these logits
/// is the arg-max of Σ_m log π^m(a|s): the product of the members' distributions, renormalised
/// (softmax(logits) ∝ Π_m π^m(a|s)^{1/K}). Members may differ in family, kernel, depth, channels and
/// memory; they must act for the same swarm with the same number of actions on the same lattice. The
/// ensemble's receptive radius is the largest member's. With one member the output is that member's,
/// bit for bit. The members stay owned by the caller.
class PolicyEnsemble {
 public:
  /// Throws std::invalid_argument for no members or members of different swarms or lattices.
  explicit PolicyEnsemble(std::vector<PolicyNetImpl*> members);

  /// `batch.kernel` must be at least kernel(); with a member that reads memory, batch.moved is required.
  PolicyOutput forward(const GraphBatch& batch) const;
  /// Puts every member in evaluation mode.
  void eval() const;

  const std::vector<PolicyNetImpl*>& members() const { return members_; }
  int kernel() const;            // the widest member's: the batch's neighbour index must cover it
  int receptive_radius() const;  // the largest member's
  bool reads_memory() const;     // any member's
  const std::string& swarm() const;
  int actions() const;
  const graph::Lattice& lattice() const;

 private:
  std::vector<PolicyNetImpl*> members_;
};

/// LocalInference (gnn/local_inference.hpp) for an ensemble: one per member, the logits their mean as
/// above. A move costs each member's recomputation and an O(N·A) mean (one member: none, its logits are
/// returned as they are).
class EnsembleInference {
 public:
  explicit EnsembleInference(const PolicyEnsemble& ensemble);

  void reset(const graph::Ensemble& ensemble, const std::uint8_t* memory = nullptr);
  void moved(const graph::Ensemble& ensemble, graph::Cell from, int cube, const std::uint8_t* memory = nullptr);
  /// K·N floats as LocalInference::logits().
  const std::vector<float>& logits() const { return members_.size() == 1 ? members_.front().logits() : mean_; }
  double value() const;

 private:
  void average();
  std::vector<LocalInference> members_;
  std::vector<float> mean_;
};

}  // namespace cubeswarm::gnn
