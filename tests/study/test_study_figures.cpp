#include "study/study_figures.hpp"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "support/text.hpp"

namespace cubeswarm::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using cubeswarm::testing::file_text;

// Three seeds of one model on the line, as a sweep would tabulate them (the runs have no models).
struct StudyFixture : ::testing::Test {
  std::string root = ::testing::TempDir() + "cubeswarm_figures_" + std::to_string(::getpid());
  std::vector<json> rows;
  StudyFigureOptions options;

  void SetUp() override {
    fs::remove_all(root);
    const double success[] = {0.5, 0.7, 0.9}, moves[] = {2, 3, 4};
    for (int seed = 0; seed < 3; ++seed) {
      rows.push_back({{"target", "line"}, {"family", "cnn"}, {"kernel", 3}, {"channels", "1-8-32"},
                      {"variant", "exact"}, {"layers", 1}, {"radius", 1}, {"seed", seed},
                      {"success_rate", success[seed]}, {"moves_per_cube", moves[seed]},
                      {"optimal_moves_per_cube", 1.5}, {"optimal_ratio", moves[seed] / 1.5},
                      {"success_rate_sample", 1.0}, {"repair_success_m1", 1.0}, {"repair_moves_m1", 1.0 + seed},
                      {"repair_optimal_moves_m1", 1.0}, {"repair_ratio_m1", 1.0 + seed}, {"train_seconds", 60},
                      {"optimal_move_share", 0.4 + 0.1 * seed}, {"labelled_states", 1000}});
    }
    options.out_dir = root + "/figures";
    options.runs_dir = root + "/runs";
  }
  void TearDown() override { fs::remove_all(root); }
};

// The charts are scripts/plot_figures.py's (tests/scripts/test_plot_figures.py): only the tables here.
TEST_F(StudyFixture, WritesTheTablesAndSkipsTheMorphWithoutModels) {
  const std::vector<std::string> written = write_study_figures(rows, options);
  EXPECT_EQ(written, (std::vector<std::string>{options.out_dir + "/table1-model-sizes.md", options.out_dir + "/summary.md"}));
  for (const std::string& path : written) EXPECT_TRUE(fs::exists(path)) << path;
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
  }
  write_study_figures(rows, options);
  const std::string summary = file_text(options.out_dir + "/summary.md");
  const std::size_t r1 = summary.find("| line | cnn3-1-8-32 | 1 | 3 |"), r2 = summary.find("| line | cnn3-1-8-8-32 | 2 | 1 |"),
                    r3 = summary.find("| line | cnn3-1-8-8-8-32 | 3 | 1 |");
  ASSERT_NE(r3, std::string::npos) << summary;
  EXPECT_LT(r1, r2);
  EXPECT_LT(r2, r3);
  // Without the repair columns: dashes in the summary.
  EXPECT_NE(summary.find("| line | cnn3-1-8-8-32 | 2 | 1 | 50.0% (50.0–50.0) | 2.00 | 1.50 | 1.33 (1.33–1.33) | – | – | – | – | – (–) |"),
            std::string::npos)
      << summary;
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

}  // namespace
}  // namespace cubeswarm::study
