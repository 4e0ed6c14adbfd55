#include "study/sweep.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "support/text.hpp"

namespace cubeswarm::study {

using namespace cubeswarm::ppo;  // the layer below: configs, training, evaluation
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

json minimal_grid() {
  return json::parse(R"({"targets": ["line", "table"], "seeds": [0, 1],
    "models": [{"family": "cnn", "kernel": 3, "channels": [1, 64, 512, 32]},
               {"family": "mr", "kernel": 5, "channels": [1, 8192, 32]}]})");
}

// The message of the invalid_argument that parsing `grid` throws ("" when it parses).
std::string grid_error(const json& grid) {
  try {
    sweep_grid_from_json(grid);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepGrid, DefaultsAreThePapersProtocol) {
  const SweepGrid grid = sweep_grid_from_json(minimal_grid());
  EXPECT_EQ(grid.eval_episodes, 500);
  ASSERT_EQ(grid.eval_modes.size(), 1u);
  EXPECT_EQ(grid.eval_modes[0], ActionMode::kGreedy);
  EXPECT_EQ(grid.repair_perturbations, (std::vector<int>{1, 3, 10}));
  EXPECT_TRUE(grid.steps.empty());
}

TEST(SweepGrid, ErrorsNameTheField) {
  auto with = [](const char* key, const json& value) {
    json g = minimal_grid();
    g[key] = value;
    return g;
  };
  EXPECT_NE(grid_error(with("colour", 1)).find("unknown key \"colour\""), std::string::npos);
  EXPECT_NE(grid_error(with("targets", json::array())).find("\"targets\" must be a non-empty array"), std::string::npos);
  EXPECT_NE(grid_error(with("targets", {"line", "nowhere.txt"})).find("targets[1]"), std::string::npos);
  EXPECT_NE(grid_error(with("targets", {"line", "line"})).find("appears twice"), std::string::npos);
  EXPECT_NE(grid_error(with("seeds", {0, 0})).find("seed 0 appears twice"), std::string::npos);
  EXPECT_NE(grid_error(with("seeds", {-1})).find("seeds[0]"), std::string::npos);
  EXPECT_NE(grid_error(with("models", {{{"family", "mr"}, {"kernel", 3}, {"channels", {1, 8, 32}}}})).find("models[0]"),
            std::string::npos);
  EXPECT_NE(grid_error(with("steps", {{"chair", 10}})).find("\"chair\", which is not among the targets"),
            std::string::npos);
  EXPECT_NE(grid_error(with("steps", 0)).find("positive"), std::string::npos);
  EXPECT_NE(grid_error(with("train", {{"seed", 3}})).find("must not set \"seed\""), std::string::npos);
  EXPECT_NE(grid_error(with("train", {{"threads", 0}})).find("threads"), std::string::npos);
  EXPECT_NE(grid_error(with("train", {{"n_stepz", 1}})).find("n_stepz"), std::string::npos);
  EXPECT_NE(grid_error(with("eval", {{"modes", {"best"}}})).find("eval.modes"), std::string::npos);
  EXPECT_NE(grid_error(with("repair", {{"perturbations", {1, 0}}})).find("repair.perturbations"), std::string::npos);
  EXPECT_NE(grid_error(with("eval", {{"end_loops", 1}})).find("eval.end_loops"), std::string::npos);
  EXPECT_NE(grid_error(with("eval", {{"planner_episodes", -1}})).find("eval.planner_episodes"), std::string::npos);
  EXPECT_NE(grid_error(with("targets", {"line:9-x"})).find("targets[0]"), std::string::npos);
  EXPECT_EQ(grid_error(minimal_grid()), "");
}

TEST(SweepPlan, TargetsThenModelsThenSeedsWithTheTargetsBudgets) {
  json g = minimal_grid();
  g["steps"] = {{"line", 5000}};
  g["train"] = {{"threads", 1}};
  const std::vector<SweepRun> runs = plan_sweep({sweep_grid_from_json(g)}, "out");
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].dir, "out/line/cnn3-1-64-512-32/seed-0");
  EXPECT_EQ(runs[1].dir, "out/line/cnn3-1-64-512-32/seed-1");
  EXPECT_EQ(runs[2].dir, "out/line/mr5-1-8192-32/seed-0");
  EXPECT_EQ(runs[7].dir, "out/table/mr5-1-8192-32/seed-1");
  for (int i = 0; i < 8; ++i) EXPECT_EQ(runs[i].index, i);
  EXPECT_EQ(runs[0].config.total_steps, 5000);       // the grid's steps
  EXPECT_EQ(runs[0].config.episode_steps, 300);      // the line's S_max
  EXPECT_EQ(runs[4].config.total_steps, 100000);     // the table's budget
  EXPECT_EQ(runs[4].config.episode_steps, 800);
  EXPECT_EQ(runs[3].config.seed, 1u);
  EXPECT_EQ(runs[3].config.threads, 1);
  EXPECT_EQ(runs[2].config.model.family, "mr");
}

TEST(SweepPlan, TargetsOfAnySizeAndRangesOfSizes) {
  json g = minimal_grid();
  g["targets"] = {"line:16", "table*2", "line:9-25"};
  g["steps"] = {{"line:9-25", 7000}};
  g["eval"] = {{"end_loops", true}, {"planner_episodes", 20}};
  const SweepGrid grid = sweep_grid_from_json(g);
  EXPECT_TRUE(grid.eval_end_loops);
  EXPECT_EQ(grid.eval_planner_episodes, 20);
  const std::vector<SweepRun> runs = plan_sweep({grid}, "out");
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].dir, "out/line_16/cnn3-1-64-512-32/seed-0");
  EXPECT_EQ(runs[0].config.episode_steps, 1600);
  EXPECT_EQ(runs[4].target, "table*2");
  EXPECT_EQ(runs[4].dir, "out/table_2/cnn3-1-64-512-32/seed-0");
  EXPECT_EQ(runs[8].target, "line:9-25");
  EXPECT_EQ(runs[8].config.total_steps, 7000);
  EXPECT_EQ(runs[8].config.episode_steps, 0) << "each size its own S_max";
}

TEST(SweepPlan, TheTrainBlocksSwarmIsEveryRunsAndItsModels) {
  json g = minimal_grid();
  g["models"] = {{{"family", "cnn"}, {"kernel", 3}, {"channels", {1, 8, 8}}}};
  g["train"] = {{"swarm", "slide2d"}};
  const std::vector<SweepRun> runs = plan_sweep({sweep_grid_from_json(g)}, "out");
  ASSERT_EQ(runs.size(), 4u);
  for (const SweepRun& run : runs) {
    EXPECT_EQ(run.config.swarm, "slide2d");
    EXPECT_EQ(run.config.model.swarm, "slide2d");
    EXPECT_EQ(run.config.model.actions, 8);
    EXPECT_NO_THROW(validate(run.config));
  }
  g["train"]["swarm"] = "hexagons";
  EXPECT_NE(grid_error(g).find("train.swarm"), std::string::npos) << grid_error(g);
}

TEST(SweepPlan, SeveralGridsOneAfterTheOtherEachRunWithItsGrid) {
  json extension = minimal_grid();
  extension["models"] = {{{"family", "rot"}, {"kernel", 3}, {"channels", {1, 8192, 32}}}};
  extension["seeds"] = {0};
  extension["eval"] = {{"modes", {"greedy"}}, {"episodes", 50}};
  const std::vector<SweepRun> runs =
      plan_sweep({sweep_grid_from_json(minimal_grid()), sweep_grid_from_json(extension)}, "out");
  ASSERT_EQ(runs.size(), 10u);
  EXPECT_EQ(runs[8].index, 8);
  EXPECT_EQ(runs[8].dir, "out/line/rot3-1-8192-32/seed-0");
  EXPECT_EQ(runs[9].dir, "out/table/rot3-1-8192-32/seed-0");
  EXPECT_EQ(runs[0].grid->eval_episodes, 500);
  EXPECT_EQ(runs[9].grid->eval_episodes, 50);
  EXPECT_EQ(runs[0].grid, runs[7].grid);  // one copy per grid

  auto plan_error = [](const std::vector<json>& grids) {
    std::vector<SweepGrid> parsed;
    for (const json& g : grids) parsed.push_back(sweep_grid_from_json(g));
    try {
      plan_sweep(parsed, "out");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // A run planned by two grids would be evaluated back and forth under two settings.
  EXPECT_EQ(plan_error({minimal_grid(), extension, extension}),
            "grids 2 and 3 both plan out/line/rot3-1-8192-32/seed-0 (a run belongs to one grid)");
}

TEST(SweepPlan, LabelsAndSubdirs) {
  EXPECT_EQ(model_label({"rot", 3, {1, 64, 512, 32}, "exact"}), "rot3-1-64-512-32");
  EXPECT_EQ(model_label({"mr", 5, {1, 64, 512, 32}, "paper"}), "mr5-1-64-512-32-paper");
  EXPECT_EQ(run_subdir("my shape", {"cnn", 3, {1, 8, 32}, "exact"}, 4), "my_shape/cnn3-1-8-32/seed-4");
}

TEST(SweepResults, CsvKeepsColumnOrderAndWritesNullAsEmpty) {
  const std::string dir = ::testing::TempDir() + "cubeswarm_sweep_results_" + std::to_string(::getpid());
  fs::remove_all(dir);
  ordered_json a = {{"target", "line"}, {"seed", 0}, {"success_rate", 0.5}, {"moves_per_cube", nullptr}};
  ordered_json b = {{"target", "a,b"}, {"seed", 1}, {"success_rate", 1.0}, {"moves_per_cube", 2.25}, {"extra", 7}};
  write_results(dir, {a, b}, 5);
  EXPECT_EQ(cubeswarm::testing::file_text(dir + "/results.csv"),
            "target,seed,success_rate,moves_per_cube,extra\n"
            "line,0,0.5,,\n"
            "\"a,b\",1,1.0,2.25,7\n");
  std::ifstream in(dir + "/results.json");
  const json table = json::parse(in);
  EXPECT_EQ(table["runs_planned"], 5);
  EXPECT_EQ(table["runs_finished"], 2);
  EXPECT_EQ(table["rows"][1]["moves_per_cube"], 2.25);
  fs::remove_all(dir);
}

TEST(SweepResults, NothingIsFinishedInAnEmptyDirectory) {
  const std::vector<SweepRun> runs = plan_sweep({sweep_grid_from_json(minimal_grid())}, "/nonexistent/sweep");
  EXPECT_FALSE(run_finished(runs[0]));
  EXPECT_TRUE(collect_results(runs).empty());
}

TEST(SweepSlurm, OneArrayTaskPerRun) {
  const std::string script = slurm_script("'/bin/cubeswarm' sweep --grid '/g.json' --out '/o'", "/o", 12, 2);
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(script.find("#SBATCH --array=0-11\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=2\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --output=/o/slurm/%A_%a.log\n"), std::string::npos);
  EXPECT_NE(script.find("exec '/bin/cubeswarm' sweep --grid '/g.json' --out '/o' --only \"$SLURM_ARRAY_TASK_ID\"\n"),
            std::string::npos);
  // Every #SBATCH line comes before the first command, as sbatch requires.
  EXPECT_LT(script.rfind("#SBATCH"), script.find("set -euo"));
}

}  // namespace
}  // namespace cubeswarm::study
