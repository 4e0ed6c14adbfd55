#include "gnn/model_config.hpp"

#include <stdexcept>

#include "gnn/offset_orbits.hpp"

namespace cubeswarm::gnn {

void ModelConfig::validate() const {
  if (family != "cnn" && family != "rot" && family != "mr")
    throw std::invalid_argument("family must be cnn, rot or mr, got '" + family + "'");
  if (kernel <= 0 || kernel % 2 == 0)
    throw std::invalid_argument("kernel must be a positive odd number, got " + std::to_string(kernel));
  if (channels.size() < 3)
    throw std::invalid_argument("channels must be [1, c1, ..., cL, c_out] with at least one k×k layer, got " +
                                std::to_string(channels.size()) + " entries");
  if (channels.front() != 1)
    throw std::invalid_argument("channels must start with 1 (one input feature per cube), got " +
                                std::to_string(channels.front()));
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] <= 0)
      throw std::invalid_argument("channels[" + std::to_string(i) + "] must be positive, got " +
                                  std::to_string(channels[i]));
  if (variant != "exact" && variant != "paper")
    throw std::invalid_argument("variant must be exact or paper, got '" + variant + "'");
  if (variant == "paper" && family != "mr")
    throw std::invalid_argument("variant paper exists only for family mr (it is the paper's mr formula)");
  if (family == "mr" && offset_orbits(kernel).mirror_symmetric())
    throw std::invalid_argument(
        "family mr needs kernel >= 5: a rotation-invariant " + std::to_string(kernel) + "x" +
        std::to_string(kernel) +
        " kernel is automatically mirror-symmetric (each of its rotation orbits is its own mirror image), "
        "so M(W) = W, the x and y blocks would always be equal and ccw/cw could not swap under a mirror; "
        "use family rot for k = 3");
}

nlohmann::json ModelConfig::to_json() const {
  return {{"family", family}, {"kernel", kernel}, {"channels", channels}, {"variant", variant}};
}

ModelConfig ModelConfig::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("model config must be a JSON object");
  ModelConfig config;
  try {
    config.family = j.at("family").get<std::string>();
    config.kernel = j.at("kernel").get<int>();
    config.channels = j.at("channels").get<std::vector<std::int64_t>>();
    if (j.contains("variant")) config.variant = j.at("variant").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("model config: ") + e.what());
  }
  config.validate();
  return config;
}

}  // namespace cubeswarm::gnn
