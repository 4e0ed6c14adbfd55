#include "ppo/reversals.hpp"

#include "env/swarm_model.hpp"

namespace cubeswarm::ppo {

void label_reversals(const RolloutBuffer& buffer, const env::SwarmModel& swarm, std::vector<std::int64_t>& reverse) {
  reverse.assign(std::size_t(buffer.size()), -1);
  for (int step = 1; step < buffer.n_steps(); ++step)
    for (int e = 0; e < buffer.n_envs(); ++e) {
      const int i = buffer.index(step, e), previous = buffer.index(step - 1, e);
      if (buffer.episode_starts[i] != 0) continue;
      const int cube = swarm.cube_of(int(buffer.actions[previous]));
      const graph::Cell from = buffer.positions(previous)[cube];
      const graph::Cell* now = buffer.positions(i);
      if (now[cube] == from) continue;  // an illegal action changes nothing
      const graph::Ensemble ensemble(std::vector<graph::Cell>(now, now + buffer.num_cubes(i)));
      if (const std::optional<env::Move> back = swarm.move_back(ensemble, cube, from))
        reverse[i] = swarm.action_of(cube, back->direction);
    }
}

}  // namespace cubeswarm::ppo
