#pragma once
// Wall-clock accounting of where training time goes.
#include <chrono>

namespace cubeswarm::ppo {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace cubeswarm::ppo
