#pragma once
// Small random models for the swarm tests: made by gnn (orthogonal init), exported densely, and read back
// as the weights a cube carries.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "gnn/model_files.hpp"
#include "swarm/dense_import.hpp"

namespace cubeswarm::testing {

struct TestModel {
  std::string dir;
  swarm::ControllerWeights weights;
};

inline TestModel make_test_model(const gnn::ModelConfig& config, std::uint64_t seed) {
  const std::string dir = ::testing::TempDir() + "swarm-model-" + config.family + std::to_string(config.kernel) + "-" +
                          config.variant + (config.runs ? "-runs" : "") + "-" + std::to_string(seed);
  std::filesystem::remove_all(dir);
  gnn::create_model(config, seed, dir);
  return {dir, swarm::weights_from_dense_export(gnn::export_dense_file(dir))};
}

}  // namespace cubeswarm::testing
