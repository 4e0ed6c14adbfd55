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

}  // namespace
}  // namespace cubeswarm::gnn
