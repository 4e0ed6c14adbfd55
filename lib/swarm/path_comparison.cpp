#include "swarm/path_comparison.hpp"

#include <algorithm>
#include <stdexcept>

namespace cubeswarm::swarm {

PathComparison compare_paths(const SwarmSummary& swarm, const std::vector<std::vector<std::vector<graph::Cell>>>& centralised) {
  if (swarm.config.swarm.voting != Voting::kGlobal) throw std::invalid_argument("path comparison needs global voting");
  if (centralised.size() != swarm.results.size()) throw std::invalid_argument("path comparison: episode counts differ");
  PathComparison c;
  for (std::size_t i = 0; i < centralised.size(); ++i) {
    const SwarmEpisode& e = swarm.results[i];
    const std::vector<std::vector<graph::Cell>>& a = e.path;
    const std::vector<std::vector<graph::Cell>>& b = centralised[i];
    if (a.empty() || b.empty() || a[0] != b[0]) throw std::invalid_argument("path comparison: episode " + std::to_string(i) + " starts differ");
    ++c.episodes;
    std::size_t k = 1;
    while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
    c.moves_compared += (long long)(k - 1);
    if (k == a.size() && k == b.size()) {
      ++c.identical;
      continue;
    }
    // Decision k − 1 made the first different move (or one run ended there).
    c.margins_at_split.push_back(k - 1 < e.margins.size() ? e.margins[k - 1] : -1.0f);
  }
  return c;
}

nlohmann::json to_json(const PathComparison& c) {
  nlohmann::json j{{"episodes", c.episodes},
                   {"identical", c.identical},
                   {"moves_compared", c.moves_compared},
                   {"splits", c.margins_at_split.size()},
                   {"margins_at_split", c.margins_at_split}};
  j["max_margin_at_split"] = c.margins_at_split.empty() ? nlohmann::json(nullptr)
                                                        : nlohmann::json(*std::max_element(c.margins_at_split.begin(), c.margins_at_split.end()));
  return j;
}

}  // namespace cubeswarm::swarm
