#include "study/study_figures.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "ppo/metrics.hpp"
#include "study/sweep.hpp"
#include "support/text.hpp"

namespace cubeswarm::study {

using namespace cubeswarm::ppo;  // the layer below: configs, training, evaluation
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using cubeswarm::testing::file_text;
using cubeswarm::testing::occurrences;

// Three seeds of one model on the line, as a sweep would tabulate them, with their metrics.csv.
struct StudyFixture : ::testing::Test {
  std::string root = ::testing::TempDir() + "cubeswarm_figures_" + std::to_string(::getpid());
  std::vector<json> rows;
  StudyFigureOptions options;

  void SetUp() override {
    fs::remove_all(root);
    const gnn::ModelConfig model{"cnn", 3, {1, 8, 32}, "exact"};
    const double success[] = {0.5, 0.7, 0.9}, moves[] = {2, 3, 4};
    for (int seed = 0; seed < 3; ++seed) {
      rows.push_back({{"target", "line"}, {"family", "cnn"}, {"kernel", 3}, {"channels", "1-8-32"},
                      {"variant", "exact"}, {"layers", 1}, {"radius", 1}, {"seed", seed},
                      {"success_rate", success[seed]}, {"moves_per_cube", moves[seed]},
                      {"optimal_moves_per_cube", 1.5}, {"optimal_ratio", moves[seed] / 1.5},
                      {"success_rate_sample", 1.0}, {"repair_success_m1", 1.0}, {"repair_moves_m1", 1.0 + seed},
                      {"repair_optimal_moves_m1", 1.0}, {"repair_ratio_m1", 1.0 + seed}, {"train_seconds", 60},
                      {"optimal_move_share", 0.4 + 0.1 * seed}, {"labelled_states", 1000}});
      const std::string dir = root + "/runs/" + run_subdir("line", model, std::uint64_t(seed));
      fs::create_directories(dir);
      std::vector<UpdateLog> log(4);
      for (int u = 0; u < 4; ++u) log[u].update = u + 1, log[u].steps = 2048 * (u + 1), log[u].episode_return = u + seed;
      write_metrics_csv(dir + "/metrics.csv", log);
    }
    options.out_dir = root + "/figures";
    options.runs_dir = root + "/runs";
  }
  void TearDown() override { fs::remove_all(root); }
};

TEST_F(StudyFixture, WritesEveryFigureAndSkipsTheMorphWithoutModels) {
  const std::vector<std::string> written = write_study_figures(rows, options);
  for (const char* name : {"fig4-success.svg", "fig4-moves.svg", "fig4-optimal-ratio.svg", "fig5-return.svg",
                           "fig5-success.svg", "fig6-repair.svg", "table1-model-sizes.md", "summary.md"}) {
    const std::string path = options.out_dir + "/" + name;
    EXPECT_NE(std::find(written.begin(), written.end(), path), written.end()) << name;
    EXPECT_TRUE(fs::exists(path)) << name;
  }
  EXPECT_FALSE(fs::exists(options.out_dir + "/morph.svg"));  // the rows' runs have no models
}

TEST_F(StudyFixture, SummaryHoldsMediansOverSeeds) {
  write_study_figures(rows, options);
  const std::string summary = file_text(options.out_dir + "/summary.md");
  // success 0.5, 0.7, 0.9: median 70%, range 50–90; moves 2, 3, 4: median 3 (ratio 2, range 1.33–2.67);
  // optimal moves 40, 50, 60%: median 50%; repair 1, 2, 3: median 2.
  EXPECT_NE(summary.find("| line | cnn3-1-8-32 | 1 | 3 | 70.0% (50.0–90.0) | 3.00 | 1.50 | 2.00 (1.33–2.67) | 100.0% | – |"
                         " 50.0% | 1000 | 2.00 (100%) | 60 s |"),
            std::string::npos)
      << summary;
}

TEST_F(StudyFixture, AnExtensionsModelsJoinTheirFamilyInRadiusOrder) {
  // An extension grid's rows come after the first grid's: a radius-3 and a radius-2 cnn, greedy only
  // and without the repair test.
  for (const auto& [channels, radius] : {std::pair<std::string, int>{"1-8-8-8-32", 3}, {"1-8-8-32", 2}}) {
    json row = rows[0];
    row["channels"] = channels, row["radius"] = radius, row["layers"] = radius;
    for (const char* key : {"success_rate_sample", "repair_success_m1", "repair_moves_m1", "repair_optimal_moves_m1",
                            "repair_ratio_m1", "optimal_move_share", "labelled_states"})
      row.erase(key);
    rows.push_back(row);
    const std::string dir = options.runs_dir + "/line/cnn3-" + channels + "/seed-0";
    fs::create_directories(dir);
    fs::copy_file(options.runs_dir + "/line/cnn3-1-8-32/seed-0/metrics.csv", dir + "/metrics.csv");
  }
  write_study_figures(rows, options);
  const std::string summary = file_text(options.out_dir + "/summary.md");
  const std::size_t r1 = summary.find("| line | cnn3-1-8-32 | 1 | 3 |"), r2 = summary.find("| line | cnn3-1-8-8-32 | 2 | 1 |"),
                    r3 = summary.find("| line | cnn3-1-8-8-8-32 | 3 | 1 |");
  ASSERT_NE(r3, std::string::npos) << summary;
  EXPECT_LT(r1, r2);
  EXPECT_LT(r2, r3);
  // Without the repair columns: dashes in the summary (and no points in the repair figure).
  EXPECT_NE(summary.find("| line | cnn3-1-8-8-32 | 2 | 1 | 50.0% (50.0–50.0) | 2.00 | 1.50 | 1.33 (1.33–1.33) | – | – | – | – | – (–) |"),
            std::string::npos)
      << summary;
}

TEST_F(StudyFixture, MovesAgainstRadiusOnlyForSuccessfulRunsWithThePapersValue) {
  write_study_figures(rows, options);
  const std::string moves = file_text(options.out_dir + "/fig4-moves.svg");
  EXPECT_NE(moves.find("paper, best model"), std::string::npos);
  // One family point (the single run at >= 80% success) and the paper's point.
  EXPECT_EQ(occurrences(moves, "<circle"), 2);
  EXPECT_NE(moves.find("success rate &gt;= 80%"), std::string::npos);
}

TEST_F(StudyFixture, ModelSizeTableMatchesSpec) {
  write_study_figures(rows, options);
  const std::string table = file_text(options.out_dir + "/table1-model-sizes.md");
  EXPECT_NE(table.find("| cnn | 3×3 | [1, 64, 512, 32] | 2 | 312579 | 312579 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| mr | 5×5 | [1, 64, 512, 32] | 4 | 492674 | 492707 |"), std::string::npos) << table;
}

TEST_F(StudyFixture, RowsWithoutTheSweepsColumnsAreRejected) {
  rows[1].erase("radius");
  try {
    write_study_figures(rows, options);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"radius\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_study_figures({}, options), std::invalid_argument);
}

// Against N: own-size rows of one shape family form a series (with the 9-cube rows of the small study),
// a range model's zero-shot evaluations another; series that never leave N <= 11 and the range run's
// own row are left out; the table lists every point with its ratios.
TEST_F(StudyFixture, ScalingFiguresDrawSeriesAgainstN) {
  std::vector<json> scale_rows = rows;  // line, N = 9 (three seeds), and a second family only at N = 9
  for (json& r : scale_rows) r["cubes"] = 9;
  json rot = scale_rows[0];
  rot["family"] = "rot";
  scale_rows.push_back(rot);
  for (int n : {16, 25}) {
    json r = scale_rows[0];
    r["target"] = "line:" + std::to_string(n);
    r["cubes"] = n;
    r["success_rate"] = 0.8;
    r["moves_per_cube"] = 0.5 * n;
    r["lower_bound_ratio"] = 1.25;
    r["planner_ratio"] = 0.75;
    r["lower_bound_per_cube"] = 0.4 * n;
    r["steps"] = 1000 * n;
    scale_rows.push_back(r);
  }
  json range = scale_rows.back();
  range["target"] = "line:9-25";
  scale_rows.push_back(range);
  std::vector<json> zero_shot;
  for (int n : {50, 100})
    zero_shot.push_back({{"trained_target", "line:9-25"}, {"target", "line:" + std::to_string(n)}, {"cubes", n},
                         {"family", "mr"}, {"kernel", 5}, {"variant", "exact"}, {"success_rate", 0.6},
                         {"moves_per_cube", 0.3 * n}, {"lower_bound_ratio", 1.5}, {"planner_ratio", 0.9}});
  const std::string out = root + "/scale";
  const std::vector<std::string> written = write_scaling_figures(scale_rows, zero_shot, out);
  for (const char* name : {"scale-success.svg", "scale-moves.svg", "scale-ratios.svg", "scale-cost.svg", "scaling.md"})
    EXPECT_NE(std::find(written.begin(), written.end(), out + "/" + name), written.end()) << name;
  const std::string md = file_text(out + "/scaling.md");
  EXPECT_EQ(occurrences(md, "| line, own size · cnn 3×3 |"), 5) << md;  // 3 seeds at 9, then 16 and 25
  EXPECT_EQ(occurrences(md, "| line:9-25, zero-shot · mr 5×5 |"), 2) << md;
  EXPECT_EQ(occurrences(md, "rot 3×3"), 0) << "a series only at N <= 11";
  EXPECT_EQ(occurrences(md, "| line:9-25 |"), 0) << "the range run's own row";
  EXPECT_NE(md.find("| line:25 | 25 | 80.0% | 12.50 | 10.00 | 1.25 |"), std::string::npos) << md;
  const std::string moves = file_text(out + "/scale-moves.svg");
  EXPECT_NE(moves.find("0.68·n²"), std::string::npos);
  EXPECT_NE(moves.find("line: lower bound"), std::string::npos);
  EXPECT_THROW(write_scaling_figures({range}, {}, out), std::invalid_argument);
}

// Swarm results against N: one series per shape family and voting mode (a table*2 point at 36 cubes
// does not overwrite the line's), null values (no success) left as gaps.
TEST_F(StudyFixture, SwarmFiguresKeepFamiliesApart) {
  std::vector<json> results;
  for (int n : {16, 36})
    for (const char* voting : {"local", "global"})
      results.push_back({{"target", "line:" + std::to_string(n)}, {"cubes", n}, {"voting", voting},
                         {"moves_per_round", std::string(voting) == "local" ? 2.5 : 1.0}, {"success_rate", 0.5},
                         {"makespan_ratio", nullptr}});
  results.push_back({{"target", "table*2"}, {"cubes", 36}, {"voting", "local"}, {"moves_per_round", 1.5},
                     {"success_rate", 0.0}, {"makespan_ratio", nullptr}});
  const std::string out = root + "/swarm";
  const std::vector<std::string> written = write_swarm_figures(results, out);
  ASSERT_EQ(written.size(), 1u);
  const std::string svg = file_text(written[0]);
  for (const char* label : {"line, local voting", "line, global voting", "table, local voting"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  EXPECT_THROW(write_swarm_figures({json{{"cubes", 9}}}, out), std::invalid_argument);
  EXPECT_THROW(write_swarm_figures({}, out), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::study
