#include "env/reward.hpp"

#include <cmath>

namespace cubeswarm::env {

double reward(int overlap, int previous, int num_cubes, int max_steps) {
  if (terminates(overlap, num_cubes)) return 1.0;
  const double fraction = double(overlap) / num_cubes;
  if (overlap >= previous) return kAlpha0 / max_steps * std::pow(fraction, kGamma0);
  return -kAlpha1 / max_steps * std::pow(fraction, kGamma1);
}

}  // namespace cubeswarm::env
