#include <gtest/gtest.h>

#include "gnn/model_config.hpp"

namespace cubeswarm::gnn {
namespace {

TEST(ModelConfig, JsonRoundTrip) {
  const ModelConfig config{"mr", 5, {1, 64, 512, 32}, "paper"};
  const ModelConfig back = ModelConfig::from_json(config.to_json());
  EXPECT_EQ(back.family, "mr");
  EXPECT_EQ(back.kernel, 5);
  EXPECT_EQ(back.channels, config.channels);
  EXPECT_EQ(back.variant, "paper");
  EXPECT_EQ(back.receptive_radius(), 4);
  EXPECT_EQ(ModelConfig::from_json({{"family", "rot"}, {"kernel", 3}, {"channels", {1, 8, 4}}}).variant, "exact");
}

TEST(ModelConfig, RejectsBadConfigs) {
  const auto bad = [](ModelConfig c) { EXPECT_THROW(c.validate(), std::invalid_argument) << c.to_json().dump(); };
  bad({"gcn", 3, {1, 8, 4}});
  bad({"cnn", 4, {1, 8, 4}});
  bad({"cnn", 3, {1, 4}});
  bad({"cnn", 3, {2, 8, 4}});
  bad({"cnn", 3, {1, 0, 4}});
  bad({"cnn", 3, {1, 8, 4}, "paper"});
  bad({"mr", 3, {1, 8, 4}});
  bad({"mr", 5, {1, 8, 4}, "other"});
  EXPECT_THROW(ModelConfig::from_json({{"family", "cnn"}}), std::invalid_argument);
  EXPECT_THROW(ModelConfig::from_json({{"family", "cnn"}, {"kernel", "3"}, {"channels", {1, 2, 3}}}), std::invalid_argument);
}

// A network with memory reads two inputs per cube, and its files say so; files without it stay as they were.
TEST(ModelConfig, MemoryAddsAnInputAndRoundTrips) {
  ModelConfig config{"cnn", 3, {2, 8, 4}};
  config.memory = "moved";
  EXPECT_EQ(config.input_channels(), 2);
  const ModelConfig back = ModelConfig::from_json(config.to_json());
  EXPECT_EQ(back.memory, "moved");
  EXPECT_EQ(back.channels, config.channels);
  EXPECT_FALSE(ModelConfig({"cnn", 3, {1, 8, 4}}).to_json().contains("memory"));
  try {
    config.channels = {1, 8, 4};  // the second input is not in the layout
    config.validate();
    ADD_FAILURE() << "a memory model with one input was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channels must start with 2"), std::string::npos) << e.what();
  }
  config.memory = "visits";
  EXPECT_THROW(config.validate(), std::invalid_argument);
  EXPECT_THROW(ModelConfig::from_json({{"family", "cnn"}, {"kernel", 3}, {"channels", {2, 8, 4}}}), std::invalid_argument);
}

TEST(ModelConfig, RunsAddOneInputPerAxisAndRoundTrip) {
  ModelConfig config{"rot", 3, {3, 8, 4}};
  config.runs = true;
  EXPECT_EQ(config.input_channels(), 3);
  const ModelConfig back = ModelConfig::from_json(config.to_json());
  EXPECT_TRUE(back.runs);
  EXPECT_EQ(back.channels, config.channels);
  EXPECT_FALSE(ModelConfig({"cnn", 3, {1, 8, 4}}).to_json().contains("runs"));
  config.memory = "moved";  // presence, memory, two runs
  EXPECT_EQ(config.input_channels(), 4);
  try {
    config.validate();
    ADD_FAILURE() << "a layout without the memory's input was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channels must start with 4 (the inputs per cube: presence, the memory \"moved\", 2 runs)"),
              std::string::npos)
        << e.what();
  }
  ModelConfig cubic{"cnn", 3, {4, 8, 4}, "exact", "pivot3d", 6, 3};
  cubic.runs = true;  // three axes
  EXPECT_NO_THROW(cubic.validate());
  ModelConfig pointwise{"cnn", 1, {3, 8, 4}};
  pointwise.runs = true;  // a 1×1 stencil has no face neighbours to follow
  EXPECT_THROW(pointwise.validate(), std::invalid_argument);
  EXPECT_THROW(ModelConfig::from_json({{"family", "cnn"}, {"kernel", 3}, {"channels", {1, 8, 4}}, {"runs", true}}),
               std::invalid_argument);
}

// What a loader would have to allocate is bounded, and numbers are whole and read unwrapped
// (tests/fuzz/regressions/model_dir, train_config).
TEST(ModelConfig, RejectsSizesBeyondTheLimitsAndNumbersThatAreNotWhole) {
  const auto bad = [](ModelConfig c) { EXPECT_THROW(c.validate(), std::invalid_argument) << c.to_json().dump(); };
  bad({"cnn", ModelConfig::kMaxKernel + 2, {1, 8, 4}});
  bad({"cnn", 3, {1, ModelConfig::kMaxChannels + 1, 4}});
  bad({"cnn", 3, {1, 1 << 14, 1 << 14, 4}});  // 2.4 · 10^9 kernel weights
  bad({"cnn", 3, std::vector<std::int64_t>(ModelConfig::kMaxLayers + 2, 1)});
  EXPECT_NO_THROW(ModelConfig({"cnn", 3, std::vector<std::int64_t>(ModelConfig::kMaxLayers + 1, 1)}).validate());
  EXPECT_NO_THROW(ModelConfig({"mr", ModelConfig::kMaxKernel, {1, 64, 512, 32}}).validate());
  for (const char* bad_json : {R"({"family": "cnn", "kernel": 3.5, "channels": [1, 8, 4]})",
                               R"({"family": "cnn", "kernel": 1e300, "channels": [1, 8, 4]})",
                               R"({"family": "cnn", "kernel": 4294967299, "channels": [1, 8, 4]})",
                               R"({"family": "cnn", "kernel": 3, "channels": [1, 8.5, 4]})",
                               R"({"family": "cnn", "kernel": 3, "channels": [1, 18446744073709551615, 4]})",
                               R"({"family": "cnn", "kernel": 3, "channels": 8})"})
    EXPECT_THROW(ModelConfig::from_json(nlohmann::json::parse(bad_json)), std::invalid_argument) << bad_json;
}

}  // namespace
}  // namespace cubeswarm::gnn
