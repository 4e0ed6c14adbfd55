#include "gnn/model_config.hpp"

#include <cstdint>
#include <stdexcept>

#include "gnn/offset_orbits.hpp"

namespace cubeswarm::gnn {

void ModelConfig::validate() const {
  if (family != "cnn" && family != "rot" && family != "mr")
    throw std::invalid_argument("family must be cnn, rot or mr, got '" + family + "'");
  if (kernel <= 0 || kernel % 2 == 0 || kernel > kMaxKernel)
    throw std::invalid_argument("kernel must be a positive odd number up to " + std::to_string(kMaxKernel) + ", got " +
                                std::to_string(kernel));
  if (channels.size() < 3)
    throw std::invalid_argument("channels must be [c0, c1, ..., cL, c_out] with at least one k×k layer, got " +
                                std::to_string(channels.size()) + " entries");
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("dimension must be 2 or 3, got " + std::to_string(dimension));
  if (runs && kernel < 3)
    throw std::invalid_argument("runs are read through the face neighbours of a k×k stencil: kernel must be >= 3, got " +
                                std::to_string(kernel));
  if (memory != "none" && memory != "moved")
    throw std::invalid_argument("memory must be none or moved, got '" + memory + "'");
  if (channels.front() != input_channels()) {
    std::string inputs = "presence";
    if (reads_memory()) inputs += ", the memory \"" + memory + "\"";
    if (runs) inputs += ", " + std::to_string(dimension) + " runs";
    throw std::invalid_argument("channels must start with " + std::to_string(input_channels()) + " (the inputs per cube: " +
                                inputs + "), got " + std::to_string(channels.front()));
  }
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i] <= 0 || channels[i] > kMaxChannels)
      throw std::invalid_argument("channels[" + std::to_string(i) + "] must be in [1, " + std::to_string(kMaxChannels) +
                                  "], got " + std::to_string(channels[i]));
  if (channels.size() > std::size_t(kMaxLayers) + 1)
    throw std::invalid_argument("at most " + std::to_string(kMaxLayers) + " layers, got " +
                                std::to_string(channels.size() - 1));
  std::int64_t dense_weights = 0;  // at most 64 terms below 2^16 · 2^16 · 15³: no overflow
  for (std::size_t i = 0; i + 1 < channels.size(); ++i)
    dense_weights += channels[i] * channels[i + 1] * (i + 2 < channels.size() ? lattice().stencil_width(kernel) : 1);
  if (dense_weights > kMaxDenseWeights)
    throw std::invalid_argument("channels ask for " + std::to_string(dense_weights) + " kernel weights, more than " +
                                std::to_string(kMaxDenseWeights));
  if (variant != "exact" && variant != "paper")
    throw std::invalid_argument("variant must be exact or paper, got '" + variant + "'");
  if (variant == "paper" && family != "mr")
    throw std::invalid_argument("variant paper exists only for family mr (it is the paper's mr formula)");
  if (swarm.empty()) throw std::invalid_argument("swarm must be named");
  if (actions < 1 || actions > kMaxActions)
    throw std::invalid_argument("actions per cube must be in [1, " + std::to_string(kMaxActions) + "], got " +
                                std::to_string(actions));
  if (swarm == "pivot2d" && actions != 2)
    throw std::invalid_argument("swarm pivot2d has 2 actions per cube, got " + std::to_string(actions));
  if (family != "cnn" && swarm != "pivot2d")
    throw std::invalid_argument("family " + family + " ties the action head to pivot2d's rotation-invariant ccw/cw "
                                "actions; swarm " + swarm + "'s actions turn with the lattice: use family cnn");
  if (swarm == "pivot2d" && dimension != 2) throw std::invalid_argument("swarm pivot2d lives on the square lattice (dimension 2)");
  if (family == "mr" && offset_orbits(kernel, lattice()).mirror_symmetric())
    throw std::invalid_argument(
        "family mr needs kernel >= 5: a rotation-invariant " + std::to_string(kernel) + "x" +
        std::to_string(kernel) +
        " kernel is automatically mirror-symmetric (each of its rotation orbits is its own mirror image), "
        "so M(W) = W, the x and y blocks would always be equal and ccw/cw could not swap under a mirror; "
        "use family rot for k = 3");
}

nlohmann::json ModelConfig::to_json() const {
  nlohmann::json j = {{"family", family}, {"kernel", kernel}, {"channels", channels}, {"variant", variant}};
  if (swarm != "pivot2d") {
    j["swarm"] = swarm;
    j["actions"] = actions;
  }
  if (dimension != 2) j["dimension"] = dimension;
  if (reads_memory()) j["memory"] = memory;
  if (runs) j["runs"] = true;
  return j;
}

ModelConfig ModelConfig::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("model config must be a JSON object");
  // Whole numbers only, read without wrapping: get<int>() of 3.5 or 2^32 + 3 would quietly be 3 (and of
  // 1e300 undefined).
  auto whole = [](const nlohmann::json& v, const std::string& what) {
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT64_MAX)))
      throw std::invalid_argument("model config: " + what + " must be a whole number, got " + v.dump());
    return v.get<std::int64_t>();
  };
  auto within = [&](const nlohmann::json& v, const std::string& what, int low, int high) {
    const std::int64_t n = whole(v, what);
    if (n < low || n > high)
      throw std::invalid_argument("model config: " + what + " must be in [" + std::to_string(low) + ", " +
                                  std::to_string(high) + "], got " + std::to_string(n));
    return int(n);
  };
  ModelConfig config;
  try {
    config.family = j.at("family").get<std::string>();
    config.kernel = within(j.at("kernel"), "kernel", 1, kMaxKernel);
    const nlohmann::json& channels = j.at("channels");
    if (!channels.is_array()) throw std::invalid_argument("model config: channels must be an array, got " + channels.dump());
    for (std::size_t i = 0; i < channels.size(); ++i)
      config.channels.push_back(whole(channels[i], "channels[" + std::to_string(i) + "]"));
    if (j.contains("variant")) config.variant = j.at("variant").get<std::string>();
    if (j.contains("swarm") != j.contains("actions"))
      throw std::invalid_argument("model config: \"swarm\" and \"actions\" go together");
    if (j.contains("swarm")) {
      config.swarm = j.at("swarm").get<std::string>();
      config.actions = within(j.at("actions"), "actions", 1, kMaxActions);
    }
    if (j.contains("dimension")) config.dimension = within(j.at("dimension"), "dimension", 2, 3);
    if (j.contains("memory")) config.memory = j.at("memory").get<std::string>();
    if (j.contains("runs")) config.runs = j.at("runs").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("model config: ") + e.what());
  }
  config.validate();
  return config;
}

}  // namespace cubeswarm::gnn
