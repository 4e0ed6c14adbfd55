#include "ppo/reversals.hpp"

#include <algorithm>
#include <optional>

#include "env/swarm_model.hpp"

namespace cubeswarm::ppo {

void label_revisits(const RolloutBuffer& buffer, const env::SwarmModel& swarm, int window,
                    std::vector<std::int64_t>& revisit) {
  const std::size_t slots = std::size_t(revisit_slots(window));
  revisit.assign(std::size_t(buffer.size()) * slots, -1);
  std::vector<std::uint8_t> on_loop(std::size_t(buffer.size()), 0);  // the moves of loops that ended episodes
  for (int step = 0; step < buffer.n_steps(); ++step)
    for (int e = 0; e < buffer.n_envs(); ++e)
      for (int back = 0; back < buffer.loop_lengths[buffer.index(step, e)] && back <= step; ++back)
        on_loop[buffer.index(step - back, e)] = 1;
  std::vector<graph::Cell> sorted;
  for (int step = 0; step < buffer.n_steps(); ++step)
    for (int e = 0; e < buffer.n_envs(); ++e) {
      const int i = buffer.index(step, e), n = buffer.num_cubes(i);
      const graph::Cell* now = buffer.positions(i);
      sorted.assign(now, now + n);
      std::sort(sorted.begin(), sorted.end());
      std::int64_t* labels = revisit.data() + std::size_t(i) * slots;
      int count = 0;
      if (on_loop[i]) labels[count++] = buffer.actions[i];
      std::optional<graph::Ensemble> ensemble;  // built once, when the first label needs it
      for (int back = 1; back <= window && back <= step; ++back) {
        if (buffer.episode_starts[buffer.index(step - back + 1, e)] != 0) break;  // the episode began after it
        const graph::Cell* earlier = buffer.positions(buffer.index(step - back, e));
        // The one cell the earlier configuration has and this one lacks (none or several: no single move).
        int missing = 0;
        graph::Cell to{};
        for (int c = 0; c < n && missing < 2; ++c)
          if (!std::binary_search(sorted.begin(), sorted.end(), earlier[c])) ++missing, to = earlier[c];
        if (missing != 1) continue;
        std::vector<graph::Cell> before(earlier, earlier + n);
        std::sort(before.begin(), before.end());
        int cube = 0;  // this configuration's cube on the cell the earlier one lacks
        while (std::binary_search(before.begin(), before.end(), now[cube])) ++cube;
        if (!ensemble) ensemble.emplace(std::vector<graph::Cell>(now, now + n));
        const std::optional<env::Move> move = swarm.move_back(*ensemble, cube, to);
        if (!move) continue;
        const std::int64_t action = swarm.action_of(cube, move->direction);
        if (std::find(labels, labels + count, action) == labels + count) labels[count++] = action;
      }
    }
}

}  // namespace cubeswarm::ppo
