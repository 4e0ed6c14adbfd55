// Training configs (config.json, train --config): ppo::train_config_from_json and ppo::validate.
// Contract: std::invalid_argument naming the field. Checked for every accepted config: each key given
// reads back as the value given (no number silently wrapped, truncated or rounded into another), and
// to_json / train_config_from_json round-trips (as load_train_config reads config.json).
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "ppo/config.hpp"

namespace {
using namespace cubeswarm;
using fuzz::require;

void check(const nlohmann::json& given) {
  const ppo::TrainConfig config = ppo::train_config_from_json(given);
  const nlohmann::json back = ppo::to_json(config);
  for (const auto& [key, value] : given.items()) {
    if (!back.contains(key)) continue;  // retired keys, and reversal_coef when 0 (checked below)
    const nlohmann::json want = key == "model" ? gnn::ModelConfig::from_json(value).to_json() : value;
    require(back[key] == want, "key \"" + key + "\" = " + value.dump() + " reads back as " + back[key].dump());
  }
  if (given.contains("reversal_coef") && !back.contains("reversal_coef"))
    require(given["reversal_coef"] == 0, "reversal_coef " + given["reversal_coef"].dump() + " reads back as 0");
  // As ppo::load_train_config reads a saved config: to_json omits reversal_coef exactly when it is 0.
  nlohmann::json saved = back;
  if (!saved.contains("reversal_coef")) saved["reversal_coef"] = 0;
  require(ppo::to_json(ppo::train_config_from_json(saved)) == back, "to_json does not round-trip");
  ppo::validate(config);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json given = nlohmann::json::parse(data, data + size, nullptr, false);
  if (given.is_discarded()) return 0;  // not JSON: the callers' json::parse reports it
  fuzz::documented_errors_only<std::invalid_argument>([&] { check(given); });
  return 0;
}
