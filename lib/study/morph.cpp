#include "study/morph.hpp"

#include <stdexcept>

#include "ppo/trained_policy.hpp"

namespace cubeswarm::study {

using namespace cubeswarm::ppo;  // the layer below: configs, training, evaluation

MorphResult morph_chain(const env::Target& from, const std::vector<std::string>& model_dirs, EvalConfig config,
                        std::optional<int> radius) {
  MorphResult morph;
  morph.frames.push_back(from.cells);
  morph.title = from.name;
  config.episodes = 1;
  config.record_paths = true;
  config.optimal = false;
  for (const std::string& dir : model_dirs) {
    const TrainedPolicy model(dir);
    const env::Target& target = model.target();
    if (target.swarm != from.swarm)
      throw std::invalid_argument("model " + dir + " is for swarm " + target.swarm->name() + ", the ensemble is " +
                                  from.swarm->name() + "'s (pass --swarm " + target.swarm->name() + ")");
    if (target.size() != from.size())
      throw std::invalid_argument("model " + dir + " is for '" + target.name + "' with " + std::to_string(target.size()) +
                                  " cubes, the ensemble has " + std::to_string(from.size()));
    config.radius = radius ? *radius : model.receptive_radius();
    config.start_cells = morph.frames.back();
    const EpisodeResult result = model.evaluate(config).results.front();
    morph.frames.insert(morph.frames.end(), result.path.begin() + 1, result.path.end());
    morph.stages.push_back({dir, target.name, result.success, result.moves});
    morph.title += " → " + target.name + " (" + std::to_string(result.moves) + (result.success ? "" : ", failed") + ")";
    if (!result.success) break;
  }
  return morph;
}

}  // namespace cubeswarm::study
