// init-model / info / policy / export-dense run as a user runs them.
#include <filesystem>
#include <fstream>

#include "support/cli_runner.hpp"

namespace {
using namespace cubeswarm::testing;
namespace fs = std::filesystem;

std::string model_dir(const std::string& family, int kernel) {
  const std::string dir = temp_path(family + std::to_string(kernel));
  fs::remove_all(dir);
  const Result r = run("init-model --family " + family + " --kernel " + std::to_string(kernel) +
                       " --channels 1,8,16,8 --seed 3 --out " + dir);
  EXPECT_EQ(r.status, 0) << stderr_text();
  return dir;
}

TEST(CliInitModel, InfoReportsTheArchitecture) {
  const std::string dir = model_dir("mr", 5);
  const Result r = run("info --model " + dir);
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["family"], "mr");
  EXPECT_EQ(j["kernel"], 5);
  EXPECT_EQ(j["radius"], 4);
  EXPECT_EQ(j["variant"], "exact");
  EXPECT_EQ(j["channels"], nlohmann::json::parse("[1, 8, 16, 8]"));
  EXPECT_GT(j["parameters"].get<int>(), 0);
  // The paper's table: rot 3×3 [1, 64, 512, 32] has 115 587 parameters.
  const std::string paper = temp_path("rot_paper");
  ASSERT_EQ(run("init-model --family rot --channels 1,64,512,32 --out " + paper).status, 0);
  EXPECT_EQ(nlohmann::json::parse(run("info --model " + paper).out)["parameters"], 115587);
}

TEST(CliInitModel, RefusesWhatCannotBeBuilt) {
  EXPECT_EQ(run("init-model --family mr --kernel 3 --channels 1,8,8 --out " + temp_path("never")).status, 2);
  EXPECT_NE(stderr_text().find("mirror"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("init-model --channels 1,8,8 --out " + temp_path("never")).status, 2);
  EXPECT_EQ(run("init-model --family cnn --channels 1,x --out " + temp_path("never")).status, 2);
  EXPECT_FALSE(fs::exists(temp_path("never")));
}

TEST(CliPolicy, OneReplyPerLineInInputOrder) {
  const std::string dir = model_dir("rot", 3);
  const Result r = run("policy --model " + dir,
                       "{\"cells\": [[0,0],[1,0],[1,1]]}\n"
                       "not json\n"
                       "{\"cells\": [[0,0],[2,0]]}\n"
                       "{\"cells\": [[0,0]]}\n");
  EXPECT_EQ(r.status, 2);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 4u);
  ASSERT_EQ(lines[0]["logits"].size(), 3u);
  EXPECT_EQ(lines[0]["logits"][0].size(), 2u);
  EXPECT_TRUE(lines[0]["value"].is_number());
  EXPECT_NE(lines[1].value("error", "").find("line 2"), std::string::npos);
  EXPECT_NE(lines[2].value("error", "").find("disconnected"), std::string::npos);
  EXPECT_EQ(lines[3]["logits"].size(), 1u);
  EXPECT_EQ(run("policy --model " + dir, "{\"cells\": [[0,0],[0,1]]}\n").status, 0);
}

TEST(CliPolicy, EveryLineGetsAnAnswerWhateverItsBytes) {
  const std::string dir = model_dir("cnn", 3);
  expect_every_line_answered(run("policy --model " + dir, hostile_json_lines(R"({"cells": [[0,0],[1,0],[2,0]]})")),
                             "policy");
}

TEST(CliExportDense, WritesTheDenseFormatOrNothing) {
  const std::string dir = model_dir("cnn", 3), out = temp_path("dense.json");
  ASSERT_EQ(run("export-dense --model " + dir + " --out " + out).status, 0) << stderr_text();
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "cubeswarm-dense-v1");
  EXPECT_EQ(j["layers"].size(), 3u);  // two 3×3 layers and the 1×1 layer
  const std::string missing = temp_path("missing.json");
  EXPECT_NE(run("export-dense --model " + temp_path("no_model") + " --out " + missing).status, 0);
  EXPECT_FALSE(fs::exists(missing));
}

}  // namespace
