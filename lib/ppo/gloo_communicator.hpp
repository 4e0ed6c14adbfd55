#pragma once
// The ranks of a data-parallel training run (ppo/communicator.hpp) exchanging over LibTorch's c10d
// with the Gloo backend: a TCPStore at the master address for the rendezvous (rank 0 serves it), then
// Gloo's TCP transport between the ranks. Every exchange waits at most `timeout_seconds`; a rank that
// stopped makes the others throw (a closed connection at once, a hung rank at the timeout) instead of
// hanging.
#include <memory>
#include <string>

#include "ppo/communicator.hpp"

namespace cubeswarm::ppo {

/// Where a rank is and where it meets the others (torchrun's RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT).
struct RankAddress {
  int rank = 0;
  int world_size = 1;
  std::string master_addr = "127.0.0.1";  ///< host of rank 0, which serves the rendezvous store
  int master_port = 29500;
  double timeout_seconds = 300;           ///< the longest any rendezvous or exchange may wait
};

class GlooCommunicator : public Communicator {
 public:
  /// Joins the group; returns once all world_size ranks have joined. Throws std::runtime_error naming the
  /// address when they do not within the timeout. The transport binds to the interface named by
  /// GLOO_SOCKET_IFNAME if set, else to 127.0.0.1 for a loopback master, else to this host's address.
  explicit GlooCommunicator(const RankAddress& address);
  ~GlooCommunicator() override;

  int rank() const override;
  int world_size() const override;
  void sum(at::Tensor& tensor) override;
  void max(at::Tensor& tensor) override;
  std::vector<std::string> all_gather(const std::string& bytes) override;

 private:
  struct Group;
  std::unique_ptr<Group> group_;
};

}  // namespace cubeswarm::ppo
