// The compact controller weights a cube loads (cube_controller WEIGHTS.bin, cubeswarm-controller-v1):
// swarm::read_controller_weights. Contract: std::invalid_argument naming what is wrong. Checked for
// every accepted file: it validates, writing it again gives a file that reads back to the same bytes,
// and a swarm of cubes carrying it decides on an ensemble.
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/swarm_decision.hpp"
#include "swarm/controller_weights.hpp"

namespace {
using namespace cubeswarm;
using fuzz::require;

std::string written(const swarm::ControllerWeights& weights) {
  std::ostringstream out(std::ios::binary);
  swarm::write_controller_weights(out, weights);
  return out.str();
}

void check(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  const swarm::ControllerWeights weights = swarm::read_controller_weights(in, "input");
  weights.validate();
  const std::string once = written(weights);
  require(once.size() == bytes.size(), "written again, the file has another size");
  std::istringstream again(once, std::ios::binary);
  require(written(swarm::read_controller_weights(again, "written")) == once, "write/read does not round-trip");
  fuzz::require_swarm_decides(weights);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = fuzz::as_text(data, size);
  fuzz::documented_errors_only<std::invalid_argument>([&] { check(bytes); });
  return 0;
}
