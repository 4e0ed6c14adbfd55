// Model directories, the dense export and the CLI facade.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "gnn/model_files.hpp"
#include "gnn/model_io.hpp"
#include "gnn/orthogonal_init.hpp"
#include "gnn/shapes.hpp"

namespace cubeswarm::gnn {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("gnn-io-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                               "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::remove_all(path); fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(ModelIo, SaveLoadRoundTripAndMetadata) {
  TempDir tmp;
  const std::string dir = (tmp.path / "model").string();
  const nlohmann::json meta = create_model({"mr", 5, {1, 4, 6, 8}, "paper"}, 9, dir);
  EXPECT_EQ(meta["parameters"], PolicyNet(ModelConfig{"mr", 5, {1, 4, 6, 8}})->parameter_count());
  EXPECT_EQ(meta["radius"], 4);
  EXPECT_EQ(model_info(dir), meta);
  PolicyNet expected(ModelConfig{"mr", 5, {1, 4, 6, 8}, "paper"});
  orthogonal_init(*expected, 9);
  PolicyNet loaded = load_model(dir);
  const auto a = expected->parameters(), b = loaded->parameters();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i]));
  // Replacing an existing model directory works and leaves no staging directories behind.
  create_model({"rot", 3, {1, 3, 4}}, 1, dir);
  EXPECT_EQ(model_info(dir)["family"], "rot");
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.path), fs::directory_iterator()), 1);
}

TEST(ModelIo, BrokenModelsAreReported) {
  TempDir tmp;
  EXPECT_THROW(load_model((tmp.path / "missing").string()), std::invalid_argument);
  const std::string dir = (tmp.path / "m").string();
  create_model({"cnn", 3, {1, 3, 4}}, 1, dir);
  std::ofstream(fs::path(dir) / "model.json") << R"({"family": "cnn", "kernel": 3, "channels": [1, 5, 4]})";
  EXPECT_THROW(load_model(dir), std::invalid_argument);  // archive does not fit the config
  std::ofstream(fs::path(dir) / "model.json") << "{";
  EXPECT_THROW(load_model(dir), std::invalid_argument);
  // model.pt is read from its tensor records only: one cut short is refused, and so is a file that is not
  // an archive (LibTorch's own reader crashed on damaged TorchScript code: fuzz_model_dir).
  create_model({"cnn", 3, {1, 3, 4}}, 1, dir);
  std::ofstream(fs::path(dir) / "model.pt", std::ios::binary | std::ios::trunc) << "PK\x03\x04 not a zip";
  EXPECT_THROW(load_model(dir), std::invalid_argument);
  const fs::path file = tmp.path / "plain";
  std::ofstream(file) << "x";
  EXPECT_THROW(create_model({"cnn", 3, {1, 3, 4}}, 1, file.string()), std::runtime_error);
}

TEST(ModelIo, ExportRunByDenseReferenceReproducesPolicy) {
  TempDir tmp;
  const auto ensembles = testing::test_ensembles(12, 20, 5);
  for (const ModelConfig& config : {ModelConfig{"cnn", 3, {1, 4, 5, 6}}, ModelConfig{"rot", 5, {1, 4, 6}},
                                    ModelConfig{"mr", 5, {1, 3, 4, 6}}, ModelConfig{"mr", 5, {1, 3, 4, 6}, "paper"}}) {
    const std::string dir = (tmp.path / ("m-" + config.family + config.variant)).string();
    create_model(config, 3, dir);
    const nlohmann::json exported = nlohmann::json::parse(export_dense_file(dir).dump());  // through text
    EXPECT_EQ(exported["format"], "cubeswarm-dense-v1");
    const DenseModel dense = dense_model_from_json(exported);
    const PolicyEvaluator policy(dir);
    for (const auto& e : ensembles) {
      const PolicyOutput out = dense_run(dense, {e.get()});
      const nlohmann::json answer = policy.evaluate(*e);
      for (int i = 0; i < e->size(); ++i)
        for (int d = 0; d < 2; ++d)
          EXPECT_NEAR(out.logits[i][d].item<double>(), answer["logits"][i][d].get<double>(), 1e-6) << config.family;
      EXPECT_NEAR(out.value[0].item<double>(), answer["value"].get<double>(), 1e-6) << config.family;
    }
  }
}

TEST(ModelIo, ExportShapesFollowSpec) {
  PolicyNet net(ModelConfig{"mr", 5, {1, 3, 4, 6}});
  const nlohmann::json j = export_dense(*net);
  EXPECT_EQ(j["layers"][0]["kind"], "split");
  EXPECT_EQ(j["layers"][1]["kind"], "pair");
  EXPECT_EQ(j["layers"][1]["weight0"].size(), 4u);
  EXPECT_EQ(j["layers"][1]["weight0"][0].size(), 3u);
  EXPECT_EQ(j["layers"][1]["weight0"][0][0].size(), 5u);
  EXPECT_EQ(j["layers"][2]["weight1"][0][0].size(), 1u);
  EXPECT_EQ(j["policy_head"]["weight0"].size(), 6u);
  EXPECT_TRUE(j["policy_head"]["bias"].is_number());
  nlohmann::json broken = j;
  broken["layers"][1]["weight0"][0].erase(0);
  EXPECT_THROW(dense_model_from_json(broken), std::invalid_argument);
  broken = j;
  broken["format"] = "other";
  EXPECT_THROW(dense_model_from_json(broken), std::invalid_argument);
  for (const nlohmann::json& kernel : {nlohmann::json(1e300), nlohmann::json(3.5), nlohmann::json(-3), nlohmann::json(99)}) {
    broken = j;
    broken["kernel"] = kernel;  // 1e300 as int was undefined behaviour (fuzz_dense_export)
    EXPECT_THROW(dense_model_from_json(broken), std::invalid_argument) << kernel;
  }
  broken = j;
  broken["actions"] = 8;  // mr has pivot2d's two actions
  EXPECT_THROW(dense_model_from_json(broken), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::gnn
