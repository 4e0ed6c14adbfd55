#pragma once
// Data-parallel PPO (issue 14): R processes ("ranks") train one model. Rank r steps its contiguous
// share of the config's environments with the seeds one process would give them, so the union of the
// ranks' rollouts is the single process's rollout; every minibatch each rank computes the loss of its
// own samples, the gradients are summed over the ranks, and every rank takes the same optimiser step.
// Everything the ranks exchange goes through Communicator. The base class is the single process
// (R = 1: every exchange returns its input), so train() reads the same for one rank and for many;
// GlooCommunicator (ppo/gloo_communicator.hpp) is the exchange between processes.
#include <string>
#include <vector>

#include <ATen/core/Tensor.h>

namespace cubeswarm::ppo {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const { return 0; }
  virtual int world_size() const { return 1; }
  /// Element-wise sum / maximum over the ranks, in place (a contiguous CPU tensor); every rank ends
  /// with the same values.
  virtual void sum(at::Tensor&) {}
  virtual void max(at::Tensor&) {}
  /// Every rank's bytes, in rank order (any lengths).
  virtual std::vector<std::string> all_gather(const std::string& bytes) { return {bytes}; }
};

/// The gradients of `parameters` summed over the ranks (a parameter without a gradient counts as 0 and
/// gets the sum). One exchange for all of them; nothing happens with one rank.
void sum_gradients(Communicator& ranks, const std::vector<at::Tensor>& parameters);

/// The environments a rank steps: [first, first + count) of `total`, in contiguous blocks as even as
/// possible (the first total % R ranks get one more).
struct EnvShare {
  int first = 0, count = 0, total = 0;
  bool owns(int env) const { return env >= first && env < first + count; }
};
/// Throws std::invalid_argument when there are fewer environments than ranks.
EnvShare env_share(int total_envs, int rank, int world_size);

}  // namespace cubeswarm::ppo
