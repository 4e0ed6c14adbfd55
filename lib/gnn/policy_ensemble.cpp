#include "gnn/policy_ensemble.hpp"

#include <algorithm>
#include <stdexcept>

#include <torch/torch.h>

#include "gnn/policy_net.hpp"

namespace cubeswarm::gnn {

PolicyEnsemble::PolicyEnsemble(std::vector<PolicyNetImpl*> members) : members_(std::move(members)) {
  if (members_.empty()) throw std::invalid_argument("an ensemble needs at least one network");
  const ModelConfig& first = members_.front()->config();
  for (const PolicyNetImpl* member : members_) {
    const ModelConfig& c = member->config();
    if (c.swarm != first.swarm || c.actions != first.actions || c.dimension != first.dimension)
      throw std::invalid_argument("ensemble members act for different swarms: " + first.swarm + " (" +
                                  std::to_string(first.actions) + " actions, " + std::to_string(first.dimension) +
                                  "D) and " + c.swarm + " (" + std::to_string(c.actions) + " actions, " +
                                  std::to_string(c.dimension) + "D)");
  }
}

PolicyOutput PolicyEnsemble::forward(const GraphBatch& batch) const {
  if (members_.size() == 1) return members_.front()->forward(batch);
  PolicyOutput mean = members_.front()->forward(batch);
  for (std::size_t m = 1; m < members_.size(); ++m) {
    const PolicyOutput out = members_[m]->forward(batch);
    mean.logits = mean.logits + out.logits;
    mean.value = mean.value + out.value;
  }
  const double k = double(members_.size());
  return {mean.logits / k, mean.value / k};
}

void PolicyEnsemble::eval() const {
  for (PolicyNetImpl* member : members_) member->eval();
}

int PolicyEnsemble::kernel() const {
  int k = 1;
  for (const PolicyNetImpl* member : members_) k = std::max(k, member->config().kernel);
  return k;
}

int PolicyEnsemble::receptive_radius() const {
  int r = 0;
  for (const PolicyNetImpl* member : members_) r = std::max(r, member->receptive_radius());
  return r;
}

bool PolicyEnsemble::reads_memory() const {
  return std::any_of(members_.begin(), members_.end(), [](const PolicyNetImpl* m) { return m->config().reads_memory(); });
}

const std::string& PolicyEnsemble::swarm() const { return members_.front()->config().swarm; }
int PolicyEnsemble::actions() const { return members_.front()->config().actions; }
const graph::Lattice& PolicyEnsemble::lattice() const { return members_.front()->config().lattice(); }

EnsembleInference::EnsembleInference(const PolicyEnsemble& ensemble) {
  members_.reserve(ensemble.members().size());
  for (const PolicyNetImpl* member : ensemble.members()) members_.emplace_back(*member);
}

void EnsembleInference::reset(const graph::Ensemble& ensemble, const std::uint8_t* memory) {
  for (LocalInference& member : members_) member.reset(ensemble, memory);
  average();
}

void EnsembleInference::moved(const graph::Ensemble& ensemble, graph::Cell from, int cube, const std::uint8_t* memory) {
  for (LocalInference& member : members_) member.moved(ensemble, from, cube, memory);
  average();
}

void EnsembleInference::average() {
  if (members_.size() == 1) return;
  const std::vector<float>& first = members_.front().logits();
  mean_.assign(first.begin(), first.end());
  for (std::size_t m = 1; m < members_.size(); ++m) {
    const std::vector<float>& logits = members_[m].logits();
    for (std::size_t a = 0; a < mean_.size(); ++a) mean_[a] += logits[a];
  }
  const float k = float(members_.size());
  for (float& x : mean_) x /= k;
}

double EnsembleInference::value() const {
  double sum = 0;
  for (const LocalInference& member : members_) sum += member.value();
  return sum / double(members_.size());
}

}  // namespace cubeswarm::gnn
