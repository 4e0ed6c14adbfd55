#include "swarm/controller_weights.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "models.hpp"

namespace cubeswarm::swarm {
namespace {

TEST(ControllerWeights, CompactFormRoundTripsExactly) {
  for (const gnn::ModelConfig& config : {gnn::ModelConfig{"cnn", 3, {1, 8, 16, 8}, "exact"}, gnn::ModelConfig{"mr", 5, {1, 4, 8, 4}, "paper"}}) {
    const ControllerWeights w = testing::make_test_model(config, 3).weights;
    std::stringstream buffer(std::ios::in | std::ios::out | std::ios::binary);
    write_controller_weights(buffer, w);
    const ControllerWeights back = read_controller_weights(buffer, "buffer");
    EXPECT_EQ(back.family, w.family);
    EXPECT_EQ(back.paper_variant, w.paper_variant);
    ASSERT_EQ(back.layers.size(), w.layers.size());
    for (std::size_t l = 0; l < w.layers.size(); ++l) {
      EXPECT_EQ(back.layers[l].kind, w.layers[l].kind);
      EXPECT_EQ(back.layers[l].matrix, w.layers[l].matrix);  // bit for bit
      EXPECT_EQ(back.layers[l].bias, w.layers[l].bias);
    }
    EXPECT_EQ(back.head, w.head);
    EXPECT_EQ(back.head_bias, w.head_bias);
    EXPECT_EQ(w.receptive_radius(), config.receptive_radius());
  }
}

TEST(ControllerWeights, BrokenFilesSayWhatIsWrong) {
  const ControllerWeights w = testing::make_test_model({"cnn", 3, {1, 4, 4}, "exact"}, 1).weights;
  std::stringstream buffer(std::ios::in | std::ios::out | std::ios::binary);
  write_controller_weights(buffer, w);
  const std::string bytes = buffer.str();
  auto error_of = [](const std::string& data) {
    std::istringstream in(data, std::ios::binary);
    try {
      read_controller_weights(in, "w.bin");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("not weights at all").find("magic"), std::string::npos);
  EXPECT_NE(error_of(bytes.substr(0, bytes.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of(bytes + "x").find("trailing"), std::string::npos);
  std::string wrong_kind = bytes;
  wrong_kind[8 + 12] = 2;  // the first layer's kind: pair, which a cnn cannot have
  EXPECT_NE(error_of(wrong_kind).find("kind"), std::string::npos);
  EXPECT_NE(error_of(wrong_kind).find("w.bin"), std::string::npos);
}

TEST(ControllerWeights, DenseImportRefusesOtherFormats) {
  EXPECT_THROW(weights_from_dense_export(nlohmann::json{{"format", "something-else"}}), std::invalid_argument);
  nlohmann::json exported = gnn::export_dense_file(testing::make_test_model({"cnn", 3, {1, 4, 4}, "exact"}, 1).dir);
  exported["layers"][0]["bias"] = {1.0};
  EXPECT_THROW(weights_from_dense_export(exported), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::swarm
