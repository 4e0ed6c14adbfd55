#pragma once
// metrics.csv (one row per PPO update); `cubeswarm figures --curve RUN` draws the training curve from it.
#include <string>
#include <vector>

#include "ppo/trainer.hpp"

namespace cubeswarm::ppo {

/// Header line plus one row per entry, written atomically.
void write_metrics_csv(const std::string& path, const std::vector<UpdateLog>& log);
/// Rows with update <= up_to_update (a resumed run drops rows logged after its checkpoint). Throws
/// std::runtime_error naming the file and line of a malformed row.
std::vector<UpdateLog> read_metrics_csv(const std::string& path, int up_to_update);

}  // namespace cubeswarm::ppo
