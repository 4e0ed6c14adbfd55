#pragma once
// `cubeswarm train --ranks R`: the ranks of a data-parallel training run (ppo/communicator.hpp) as R
// processes on this machine, meeting on the loopback interface.
#include <string>
#include <vector>

namespace cubeswarm::cli {

/// A TCP port on 127.0.0.1 that was free a moment ago (for the ranks' rendezvous).
int free_loopback_port();

/// Runs this program once per rank: `arguments` (the subcommand and its options, without --ranks) with
/// --rank i --world-size R --master-addr 127.0.0.1 --master-port `port` appended. Waits for all of them;
/// as soon as one fails, stops the others and returns 1 after saying which rank failed how (a rank whose
/// partner died would fail on its own, at the latest at its timeout); 0 when every rank succeeded. The
/// ranks also stop when this process dies.
int run_local_ranks(const std::vector<std::string>& arguments, int ranks, int port);

}  // namespace cubeswarm::cli
