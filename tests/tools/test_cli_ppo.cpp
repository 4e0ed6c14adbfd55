// train / eval / repair / morph run as a user runs them, on a 4-cube target small enough for seconds.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support/cli_runner.hpp"

namespace {
using namespace cubeswarm::testing;
namespace fs = std::filesystem;

// One tiny trained model shared by the tests of this file (trained on first use).
const std::string& trained_dir() {
  static const std::string dir = [] {
    const std::string root = ::testing::TempDir() + "cubeswarm_cli_ppo_" + std::to_string(::getpid());
    fs::remove_all(root);
    fs::create_directories(root);
    std::ofstream(root + "/square.txt") << "##\n##\n";
    std::ofstream(root + "/config.json") << R"({"target": ")" << root << R"(/square.txt", "model": {"family": "rot",
      "kernel": 3, "channels": [1, 8, 16, 8]}, "n_steps": 128, "batch_size": 32, "n_epochs": 2,
      "episode_steps": 30, "total_steps": 256, "threads": 1})";
    const Result r = run("train --config " + root + "/config.json --out " + root + "/run --quiet");
    EXPECT_EQ(r.status, 0) << stderr_text();
    return root + "/run";
  }();
  return dir;
}

TEST(CliTrain, WritesModelConfigAndMetrics) {
  const std::string& dir = trained_dir();
  for (const char* file : {"model/model.pt", "model/model.json", "config.json", "metrics.csv"})
    EXPECT_TRUE(fs::exists(dir + "/" + file)) << file;
  std::ifstream config(dir + "/config.json");
  const nlohmann::json resolved = nlohmann::json::parse(config);
  EXPECT_EQ(resolved["total_steps"], 256);
  EXPECT_EQ(resolved["model"]["family"], "rot");
  // The trained model is an ordinary model directory for the gnn subcommands.
  const Result info = run("info --model " + dir + "/model");
  ASSERT_EQ(info.status, 0);
  EXPECT_EQ(nlohmann::json::parse(info.out)["family"], "rot");
}

// The training curve is drawn on demand (scripts/plot_figures.py), from metrics.csv and the target of config.json.
TEST(CliFigures, DrawsATrainingCurveFromTheMetrics) {
  const std::string& dir = trained_dir();
  const Result r = run("figures --curve " + dir);
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(r.out)["written"], nlohmann::json::array({dir + "/curve.svg"}));
  const std::string svg = file_text(dir + "/curve.svg");
  for (const char* text : {"cubeswarm training: ", "square.txt", "success rate", "episode return", "episode length"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
}

// Runs side by side go to --out/NAME.svg; runs of the same settings are labelled by their directories.
TEST(CliFigures, ComparesRunsInOneFigure) {
  const std::string& dir = trained_dir();
  const std::string out = fs::path(dir).parent_path().string() + "/compared";
  const Result r = run("figures --compare " + dir + "," + dir + " --out " + out + " --name seeds");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(r.out)["written"], nlohmann::json::array({out + "/seeds.svg"}));
  const std::string svg = file_text(out + "/seeds.svg");
  for (const std::string& text : {std::string("validation starts: greedy success"), dir})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  EXPECT_NE(run("figures --compare " + dir + " --out " + out).status, 0) << "one run is no comparison";
}

// A run killed before its first checkpoint leaves nothing to resume: --resume then starts from the
// beginning and ends exactly where a run without it does.
TEST(CliTrain, ResumeWithNothingToResumeStartsFromTheBeginning) {
  const std::string& dir = trained_dir();
  const std::string root = fs::path(dir).parent_path().string(), out = root + "/resumed-from-nothing";
  fs::remove_all(out);
  fs::create_directories(out);  // as a killed run leaves it: a directory without checkpoints
  const Result r = run("train --config " + root + "/config.json --out " + out + " --resume --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(file_text(out + "/model/model.pt"), file_text(dir + "/model/model.pt"));
}

TEST(CliTrain, BadConfigFileIsAUsageErrorAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "cubeswarm_cli_progress_" + std::to_string(::getpid());
  const Result r = run("train --target line --channels 1,4,4,4 --steps 64 --threads 1 --out " + out +
                       " --config /dev/null");
  EXPECT_NE(r.status, 0);  // /dev/null is not a config: a usage error, nothing trained
  EXPECT_NE(stderr_text().find("--config /dev/null"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliTrain, BadOptionsAreUsageErrors) {
  EXPECT_EQ(run("train --family cnn --kernel 4 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("kernel"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --family mr --kernel 3 --out /tmp/never").status, 2);
  EXPECT_EQ(run("train --steps many --out /tmp/never").status, 2);
  EXPECT_EQ(run("train --target nowhere.txt --out /tmp/never").status, 1);
  EXPECT_NE(stderr_text().find("nowhere.txt"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --bogus 1").status, 2);
  EXPECT_EQ(run("train --curriculum maybe --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("on or off"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --curriculum-max 48 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("curriculum_max must be a power of two from 1 to 4096"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --imitation -1 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("imitation_coef"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --end-loops maybe --out /tmp/never").status, 2);
  EXPECT_EQ(run("train --mask-radius wide --out /tmp/never").status, 2);
  EXPECT_EQ(run("train --mask-radius -2 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("mask_radius"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --select-every 1 --select-average 1 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("select_average must be in [0, 1)"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --select-average 0.5 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("select_average needs select_every"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --help").status, 0);
  EXPECT_NE(run("train --help").out.find("--imitation"), std::string::npos);
}

// --end-loops, --mask-radius and --select-average reach the run: its config, metrics.csv's columns,
// selection.json and stdout say which model was kept.
TEST(CliTrain, EndLoopsAndTheWeightAverageReachTheRun) {
  const std::string root = fs::path(trained_dir()).parent_path().string(), out = root + "/end-loops-average";
  const Result r = run("train --config " + root + "/config.json --end-loops on --select-every 1 --select-episodes 4 "
                       "--select-average 0.5 --mask-radius model --out " + out + " --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json result = nlohmann::json::parse(r.out), config = nlohmann::json::parse(file_text(out + "/config.json"));
  const nlohmann::json selection = nlohmann::json::parse(file_text(out + "/selection.json"));
  EXPECT_EQ(config.at("end_loops"), true);
  EXPECT_EQ(config.at("mask_radius"), 2) << "the receptive-field radius of two 3x3 layers";
  EXPECT_EQ(config.at("select_average"), 0.5);
  EXPECT_EQ(result.at("selected_from"), selection.at("selected_from"));
  EXPECT_TRUE(selection.at("validations")[0].contains("average_success_rate"));
  const std::string metrics = file_text(out + "/metrics.csv");
  const std::string header = metrics.substr(0, metrics.find('\n'));
  for (const char* column : {",loop_rate", ",validation_average_success"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
}

// A model with memory trains, takes the same moves on both paths of eval and in the swarm, and answers
// policy queries with and without "moved".
// The batched and the incremental greedy evaluation of a run take the same moves (6 episodes).
void expect_both_eval_paths_agree(const std::string& run_dir) {
  const std::string eval = "eval --model " + run_dir + " --episodes 6 --end-loops";
  const Result batched = run(eval), incremental = run(eval + " --incremental");
  ASSERT_EQ(batched.status, 0) << stderr_text();
  ASSERT_EQ(incremental.status, 0) << stderr_text();
  const nlohmann::json b = nlohmann::json::parse(batched.out), i = nlohmann::json::parse(incremental.out);
  EXPECT_EQ(b.at("success_rate"), i.at("success_rate"));
  EXPECT_EQ(b.at("moves_per_cube"), i.at("moves_per_cube"));
}

// The swarm with global voting takes eval's moves in each of 6 episodes.
void expect_swarm_takes_evals_moves(const std::string& run_dir) {
  const Result swarm = run("swarm --model " + run_dir + " --episodes 6 --compare-eval");
  ASSERT_EQ(swarm.status, 0) << stderr_text();
  const nlohmann::json compared = nlohmann::json::parse(swarm.out).at("compare_eval");
  EXPECT_EQ(compared.at("identical"), 6) << compared.dump();
  EXPECT_GT(compared.at("moves_compared"), 6);
}

TEST(CliTrain, MemoryModelsTrainEvaluateAndAnswer) {
  const std::string root = fs::path(trained_dir()).parent_path().string(), out = root + "/memory";
  const Result r = run("train --config " + root + "/config.json --memory moved --end-loops on --out " + out + " --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json model = nlohmann::json::parse(file_text(out + "/model/model.json"));
  EXPECT_EQ(model.at("memory"), "moved");
  EXPECT_EQ(model.at("channels")[0], 2);
  expect_both_eval_paths_agree(out);
  const std::string cells = R"("cells": [[0, 0], [1, 0], [2, 0], [2, 1]])";
  const Result answers = run("policy --model " + out + "/model", "{" + cells + "}\n{" + cells + R"(, "moved": [0, 0, 0, 0]})" + "\n{" +
                                                          cells + R"(, "moved": [1, 1, 0, 1]})" + "\n{" + cells +
                                                          R"(, "moved": [1, 2, 0, 1]})" + "\n");
  EXPECT_EQ(answers.status, 2);
  std::vector<nlohmann::json> lines;
  std::istringstream in(answers.out);
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], lines[1]) << "without \"moved\" no cube has moved";
  EXPECT_NE(lines[1].at("logits"), lines[2].at("logits"));
  EXPECT_NE(lines[3].at("error").get<std::string>().find("0 or 1"), std::string::npos);
  // Each cube of the swarm remembers whether it has moved and tells the cubes within its first layer's
  // radius: global voting takes eval's moves (without that message it takes none of them).
  expect_swarm_takes_evals_moves(out);
}

// A model that reads runs trains, evaluates the same on both paths (the incremental one recounting the
// lines a move changes), answers queries and exports them, and the swarm, counting them by messages,
// takes eval's moves.
// (cnn: the rot family's exact ties between symmetric cubes may round apart on the two paths.)
TEST(CliTrain, RunModelsTrainEvaluateAndExport) {
  const std::string root = fs::path(trained_dir()).parent_path().string(), out = root + "/runs";
  const Result r = run("train --config " + root + "/config.json --family cnn --runs on --end-loops on --out " + out + " --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json model = nlohmann::json::parse(file_text(out + "/model/model.json"));
  EXPECT_EQ(model.at("runs"), true);
  EXPECT_EQ(model.at("channels")[0], 3);
  expect_both_eval_paths_agree(out);
  const Result answer = run("policy --model " + out + "/model", R"({"cells": [[0, 0], [1, 0], [2, 0], [2, 1]]})" "\n");
  ASSERT_EQ(answer.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(answer.out).at("logits").size(), 4u);
  ASSERT_EQ(run("export-dense --model " + out + "/model --out " + root + "/runs-dense.json").status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(file_text(root + "/runs-dense.json")).at("runs"), true);
  expect_swarm_takes_evals_moves(out);
  EXPECT_EQ(run("train --config " + root + "/config.json --runs maybe --out " + root + "/never").status, 2);
  EXPECT_NE(stderr_text().find("--runs must be on or off"), std::string::npos) << stderr_text();
}

// With --select-every the run's model/ is the best validated policy: stdout names its update, and
// selection.json lists the validations.
TEST(CliTrain, ModelSelectionWritesTheSelectedAndTheLastModel) {
  const std::string& dir = trained_dir();
  const std::string root = fs::path(dir).parent_path().string(), out = root + "/selected";
  const Result r = run("train --config " + root + "/config.json --select-every 1 --select-episodes 4 --out " + out +
                       " --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json result = nlohmann::json::parse(r.out);
  const nlohmann::json selection = nlohmann::json::parse(file_text(out + "/selection.json"));
  EXPECT_EQ(result.at("selected_update"), selection.at("selected_update"));
  EXPECT_EQ(selection.at("validations").size(), result.at("updates"));
  EXPECT_EQ(selection.at("episodes"), 4);
  // The training is the one without selection: its final weights are last-model's.
  EXPECT_EQ(file_text(out + "/last-model/model.pt"), file_text(dir + "/model/model.pt"));
  EXPECT_TRUE(fs::exists(out + "/model/model.json"));
  // A run's model directories evaluate with the run's config: the last model as the selected one.
  for (const char* model : {"/last-model", "/model/"}) {
    const Result e = run("eval --model " + out + model + " --episodes 4");
    ASSERT_EQ(e.status, 0) << model << ": " << stderr_text();
    EXPECT_EQ(nlohmann::json::parse(e.out).at("episodes"), 4);
  }
  nlohmann::json of_model_dir = nlohmann::json::parse(run("eval --model " + out + "/model").out),
                 of_run = nlohmann::json::parse(run("eval --model " + out).out);
  of_model_dir.erase("model"), of_run.erase("model");  // the path given
  EXPECT_EQ(of_model_dir, of_run);
  // The training curve shows the validations and marks the update chosen.
  ASSERT_EQ(run("figures --curve " + out).status, 0) << stderr_text();
  const std::string svg = file_text(out + "/curve.svg");
  EXPECT_NE(svg.find("validation starts: greedy success"), std::string::npos);
  EXPECT_NE(svg.find("chosen: update " + result.at("selected_update").dump()), std::string::npos);
  EXPECT_EQ(run("train --select-every 1 --select-episodes 0 --out /tmp/never").status, 2);
  EXPECT_NE(stderr_text().find("select_episodes"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists("/tmp/never"));
}

// metrics.csv as columns by name.
std::map<std::string, std::vector<double>> metrics_columns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (const std::string& name : names) {
      std::string cell;
      std::getline(row, cell, ',');
      columns[name].push_back(std::strtod(cell.c_str(), nullptr));
    }
  }
  return columns;
}

// --curriculum-gated: written to config.json; the first update draws level 1 only (no level has successes).
TEST(CliTrain, GatedCurriculumStartsAtTheFirstLevelOnly) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_gated_" + std::to_string(::getpid());
  fs::remove_all(root);
  const Result r = run("train --target line --channels 1,8,8 --steps 128 --n-steps 64 --envs 2 --episode 20"
                       " --threads 1 --curriculum-max 4096 --curriculum-gated on --quiet --out " + root);
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(file_text(root + "/config.json")).at("curriculum_gated"), true);
  const auto columns = metrics_columns(root + "/metrics.csv");
  EXPECT_EQ(columns.at("start_share_m1").front(), 1);
  EXPECT_EQ(columns.at("start_share_m2").front(), 0);
  EXPECT_EQ(columns.at("start_share_m4096").front(), 0);
  EXPECT_EQ(run("train --curriculum-gated maybe --out /tmp/never").status, 2);
  fs::remove_all(root);
}

TEST(CliTrain, CurriculumAndDemonstrationsAreLoggedAndEvaluated) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_demo_" + std::to_string(::getpid());
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root + "/square.txt") << "##\n##\n";
  const Result r = run("train --target " + root + "/square.txt --family rot --kernel 3 --channels 1,8,8 --steps 256"
                       " --n-steps 64 --episode 20 --threads 1 --curriculum on --curriculum-max 4096 --imitation 0.5 --quiet"
                       " --out " + root + "/run");
  ASSERT_EQ(r.status, 0) << stderr_text();
  std::ifstream config(root + "/run/config.json");
  const nlohmann::json resolved = nlohmann::json::parse(config);
  EXPECT_EQ(resolved["curriculum"], true);
  EXPECT_EQ(resolved["curriculum_max"], 4096);
  EXPECT_EQ(resolved["imitation_coef"], 0.5);
  EXPECT_EQ(resolved["n_steps"], 64);
  const auto columns = metrics_columns(root + "/run/metrics.csv");
  for (const char* column : {"start_random_share", "start_share_m1", "success_m32", "imitation_loss", "labelled_states"})
    EXPECT_EQ(columns.count(column), 1u) << column;
  // The top level is drawn (its weight ε from the first update on) and logged in its own column.
  ASSERT_EQ(columns.count("start_share_m4096"), 1u);
  EXPECT_GT(columns.at("start_share_m4096").front(), 0);
  const Result e = run("eval --model " + root + "/run --episodes 10");
  ASSERT_EQ(e.status, 0) << stderr_text();
  const nlohmann::json summary = nlohmann::json::parse(e.out);
  ASSERT_TRUE(summary["optimal_move_share"].is_number());
  EXPECT_GE(summary["optimal_move_share"].get<double>(), 0);
  EXPECT_LE(summary["optimal_move_share"].get<double>(), 1);
  fs::remove_all(root);
}

std::string data_parallel_config(const std::string& root) {
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root + "/config.json") << R"({"target": "line", "model": {"family": "cnn", "kernel": 3,
    "channels": [1, 8, 16, 8]}, "num_envs": 4, "n_steps": 32, "batch_size": 16, "n_epochs": 2, "episode_steps": 30,
    "total_steps": 384, "curriculum_max": 4, "curriculum_window": 4, "threads": 1, "seed": 5})";
  return root + "/config.json";
}

// `train --ranks 2` (two processes on loopback, ppo/communicator.hpp) against one process: every
// metrics.csv column but the times to float rounding (tests/ppo/test_data_parallel.cpp tells which
// are exact), one summary on stdout, files from rank 0 only.
TEST(CliTrain, TwoLocalRanksTrainWhatOneProcessTrains) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_ranks_" + std::to_string(::getpid());
  const std::string config = data_parallel_config(root);
  const Result alone = run("train --config " + config + " --out " + root + "/alone --quiet");
  ASSERT_EQ(alone.status, 0) << stderr_text();
  const Result ranks = run("train --config " + config + " --ranks 2 --out " + root + "/ranks");
  ASSERT_EQ(ranks.status, 0) << stderr_text();
  ASSERT_EQ(ranks.lines().size(), 1u) << ranks.out;
  EXPECT_EQ(ranks.lines()[0]["steps"], 384);
  EXPECT_EQ(occurrences(stderr_text(), "[train] update 3/3"), 1) << "progress from rank 0 only";
  const auto a = metrics_columns(root + "/ranks/metrics.csv"), b = metrics_columns(root + "/alone/metrics.csv");
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, values] : b) {
    if (name == "seconds" || name == "steps_per_second" || name.find("_seconds") != std::string::npos) continue;
    ASSERT_EQ(a.at(name).size(), values.size()) << name;
    for (std::size_t u = 0; u < values.size(); ++u) {
      if (std::isnan(values[u])) {
        EXPECT_TRUE(std::isnan(a.at(name)[u])) << name << " of update " << u + 1;
        continue;
      }
      EXPECT_NEAR(a.at(name)[u], values[u], 1e-5 * (1 + std::abs(values[u]))) << name << " of update " << u + 1;
    }
  }
  EXPECT_TRUE(fs::exists(root + "/ranks/model/model.pt"));
  EXPECT_FALSE(fs::exists(root + "/ranks/checkpoints"));
  fs::remove_all(root);
}

// A rank whose partner stops fails at once with an error naming itself, instead of waiting forever:
// rank 1 trains one update, rank 0 three.
TEST(CliTrain, ARankWhosePartnerStopsFailsWithAClearError) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_rank_stops_" + std::to_string(::getpid());
  const std::string config = data_parallel_config(root);
  const std::string port = std::to_string(20000 + ::getpid() % 20000);
  const std::string rank = " --world-size 2 --master-port " + port + " --rank-timeout 60 --quiet --config " + config;
  // One brace group, so that the runner's stderr redirection takes both ranks, not only the last command.
  const Result r = run_program("{ " + std::string(CUBESWARM_BINARY),
                               "train --rank 1 --steps 128 --out " + root + "/one" + rank + " & " + CUBESWARM_BINARY +
                                   " train --rank 0 --out " + root + "/zero" + rank + "; status=$?; wait; exit $status; }");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(stderr_text().find("rank 0 of 2"), std::string::npos) << stderr_text();
  EXPECT_NE(stderr_text().find("has one of them stopped?"), std::string::npos) << stderr_text();
  fs::remove_all(root);
}

TEST(CliTrain, RanksRefuseWhatTheyDoNotSupport) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_ranks_refuse_" + std::to_string(::getpid());
  const std::string config = data_parallel_config(root);
  const Result r = run("train --config " + config + " --ranks 2 --greedy-rows 2 --out " + root + "/run --quiet");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(stderr_text().find("imitation_greedy_rows"), std::string::npos) << stderr_text();
  EXPECT_NE(stderr_text().find("exited with status 1"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("train --ranks 0 --out " + root + "/never").status, 2);
  EXPECT_EQ(run("train --ranks 2 --rank 1 --out " + root + "/never").status, 2);
  EXPECT_EQ(run("train --rank 2 --world-size 2 --out " + root + "/never").status, 2);
  fs::remove_all(root);
}

TEST(CliEval, ReportsTheProtocolsFields) {
  const Result r = run("eval --model " + trained_dir() + " --episodes 20 --mode unstuck");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"success_rate", "moves_per_cube", "optimal_ratio", "globally_illegal_moves", "episodes",
                          "mode", "radius"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["episodes"], 20);
  EXPECT_EQ(j["mode"], "unstuck");
  EXPECT_EQ(j["radius"], 2);  // two 3×3 layers: receptive-field radius 2
  EXPECT_EQ(j["globally_illegal_moves"], 0);
  const Result global = run("eval --model " + trained_dir() + " --episodes 5 --radius global");
  EXPECT_EQ(nlohmann::json::parse(global.out)["radius"], "global");
  const Result random_ties = run("eval --model " + trained_dir() + " --episodes 5 --ties random");
  ASSERT_EQ(random_ties.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(random_ties.out)["ties"], "random");
  const Result stale_ties = run("eval --model " + trained_dir() + " --episodes 5 --ties stale --end-loops");
  ASSERT_EQ(stale_ties.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(stale_ties.out)["ties"], "stale");
}

TEST(CliEval, AnyModelOnAnyTargetWithBoundsAndPlanner) {
  const Result r = run("eval --model " + trained_dir() + " --target line:20 --episodes 4 --planner-episodes 2 --end-loops");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["target"], "line:20");
  EXPECT_EQ(j["cubes"], 20);
  EXPECT_EQ(j["planner_starts"], 2);
  EXPECT_TRUE(j["optimal_ratio"].is_null());
  EXPECT_TRUE(j.contains("lower_bound_ratio"));
  EXPECT_EQ(run("eval --model " + trained_dir() + " --target line:x").status, 2);
  EXPECT_EQ(run("eval --model " + trained_dir() + " --planner-episodes -1").status, 2);
}

// The starts --write-starts keeps are the evaluated ones: bound and plan, given them, answer with the
// episodes' own lower bounds and planner lengths.
TEST(CliEval, WrittenStartsReplayInBoundAndPlan) {
  const std::string out = temp_path("eval.json");
  const Result r = run("eval --model " + trained_dir() + " --target line:14 --episodes 3 --planner-episodes 3 --out " +
                       out + " --write-starts");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json full = nlohmann::json::parse(file_text(out));
  ASSERT_EQ(full["results"].size(), 3u);
  std::string queries;
  for (const nlohmann::json& episode : full["results"]) {
    ASSERT_EQ(episode["start"]["cells"].size(), 14u);
    queries += episode["start"].dump() + "\n";
  }
  const std::vector<nlohmann::json> bounds = run("bound --target line:14", queries).lines();
  const std::vector<nlohmann::json> plans = run("plan --target line:14", queries).lines();
  ASSERT_EQ(bounds.size(), 3u);
  ASSERT_EQ(plans.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(bounds[i]["lower_bound"], full["results"][i]["lower_bound"]) << i;
    EXPECT_EQ(plans[i]["length"], full["results"][i]["planner"]) << i;
  }
  const Result without = run("eval --model " + trained_dir() + " --target line:14 --episodes 3 --out " + out);
  EXPECT_FALSE(nlohmann::json::parse(file_text(out))["results"][0].contains("start")) << "starts are opt-in";
  EXPECT_EQ(without.status, 0);
  EXPECT_EQ(run("eval --model " + trained_dir() + " --episodes 3 --write-starts").status, 2) << "needs --out";
  EXPECT_NE(stderr_text().find("--out"), std::string::npos) << stderr_text();
}

TEST(CliEval, BadInputSaysWhat) {
  EXPECT_NE(run("eval --model /nonexistent/run").status, 0);
  EXPECT_NE(stderr_text().find("/nonexistent/run"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("eval --model " + trained_dir() + " --mode best").status, 2);
  EXPECT_NE(stderr_text().find("best"), std::string::npos);
  EXPECT_EQ(run("eval --model " + trained_dir() + " --radius wide").status, 2);
  EXPECT_EQ(run("eval --model " + trained_dir() + " --episodes 0").status, 2);
  EXPECT_EQ(run("eval --model " + trained_dir() + " --ties last").status, 2);
  EXPECT_NE(stderr_text().find("--ties"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("eval --model " + trained_dir() + " --no-revisit cells").status, 2);
  EXPECT_NE(stderr_text().find("--no-revisit"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("eval --model " + trained_dir() + " --no-revisit walk --mode sample").status, 2);
  EXPECT_NE(stderr_text().find("greedy"), std::string::npos) << stderr_text();
}

// A mirrored model is a run of its own that eval reads; an ensemble of a model with itself acts as the
// model does, and the members are named in the output.
TEST(CliEval, MirroredModelsAndEnsembles) {
  const std::string mirrored = temp_path("mirrored-run");
  fs::remove_all(mirrored);
  const Result m = run("mirror --model " + trained_dir() + " --out " + mirrored);
  ASSERT_EQ(m.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(m.out)["family"], "rot");
  for (const char* file : {"config.json", "model/model.json", "model/model.pt"})
    EXPECT_TRUE(fs::exists(mirrored + "/" + file)) << file;
  EXPECT_EQ(run("mirror --model " + trained_dir() + " --out " + mirrored).status, 2) << "an existing run is kept";
  EXPECT_NE(stderr_text().find("holds a run"), std::string::npos) << stderr_text();

  const std::string options = " --episodes 12 --end-loops";
  const nlohmann::json alone = nlohmann::json::parse(run("eval --model " + trained_dir() + options).out);
  const Result twice = run("eval --model " + trained_dir() + " --ensemble " + trained_dir() + options);
  ASSERT_EQ(twice.status, 0) << stderr_text();
  nlohmann::json same = nlohmann::json::parse(twice.out);
  EXPECT_EQ(same["ensemble"], nlohmann::json::array({trained_dir()}));
  same.erase("ensemble");
  EXPECT_EQ(same, alone);
  const Result with_image = run("eval --model " + trained_dir() + " --ensemble " + mirrored + options);
  ASSERT_EQ(with_image.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(with_image.out)["ensemble"], nlohmann::json::array({mirrored}));

  EXPECT_EQ(run("eval --model " + trained_dir() + " --ensemble " + mirrored + ",").status, 2);
  EXPECT_NE(stderr_text().find("empty item"), std::string::npos) << stderr_text();
  EXPECT_NE(run("eval --model " + trained_dir() + " --ensemble /nonexistent/member").status, 0);
  EXPECT_NE(stderr_text().find("/nonexistent/member"), std::string::npos) << stderr_text();
}

// Flattens every number of a JSON document, in order.
void numbers_of(const nlohmann::json& j, std::vector<double>& out) {
  if (j.is_number()) out.push_back(j.get<double>());
  for (const auto& item : j) if (j.is_structured()) numbers_of(item, out);
}

TEST(CliTrain, InitStartsFromATrainedModelsWeights) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_init_" + std::to_string(::getpid());
  fs::remove_all(root);
  fs::create_directories(root);
  std::ifstream trained_config(trained_dir() + "/config.json");
  nlohmann::json config = nlohmann::json::parse(trained_config);
  config["learning_rate"] = 1e-30;  // one update that cannot move the weights: the run ends where it starts
  config["init_model"] = trained_dir();
  std::ofstream(root + "/config.json") << config.dump();
  ASSERT_EQ(run("train --config " + root + "/config.json --out " + root + "/run --quiet").status, 0) << stderr_text();
  std::ifstream saved(root + "/run/config.json");
  EXPECT_EQ(nlohmann::json::parse(saved)["init_model"], trained_dir());
  std::vector<double> before, after;
  ASSERT_EQ(run("export-dense --model " + trained_dir() + "/model --out " + root + "/before.json").status, 0);
  ASSERT_EQ(run("export-dense --model " + root + "/run/model --out " + root + "/after.json").status, 0);
  numbers_of(nlohmann::json::parse(cubeswarm::testing::file_text(root + "/before.json")), before);
  numbers_of(nlohmann::json::parse(cubeswarm::testing::file_text(root + "/after.json")), after);
  ASSERT_EQ(before.size(), after.size());
  ASSERT_GT(before.size(), 100u);
  for (std::size_t i = 0; i < before.size(); ++i) ASSERT_NEAR(after[i], before[i], 1e-20) << i;
  // Another architecture is refused, naming the init model.
  EXPECT_NE(run("train --config " + root + "/config.json --channels 1,8,8 --out " + root + "/other --quiet").status, 0);
  EXPECT_NE(stderr_text().find("init_model"), std::string::npos) << stderr_text();
}

// A short run of another swarm model end to end: train, the files record the swarm, eval on its model,
// the mismatch and rot refused with their reasons.
void train_and_evaluate_other_swarm(const std::string& swarm, const std::string& target, int actions) {
  const std::string root = ::testing::TempDir() + "cubeswarm_cli_" + swarm + "_" + std::to_string(::getpid());
  fs::remove_all(root);
  const Result r = run("train --swarm " + swarm + " --target " + target + " --channels 1,8,16,8 --n-steps 64 --envs 2 "
                       "--steps 256 --threads 1 --quiet --out " + root);
  ASSERT_EQ(r.status, 0) << stderr_text();
  std::ifstream config(root + "/config.json");
  EXPECT_EQ(nlohmann::json::parse(config)["swarm"], swarm);
  std::ifstream model(root + "/model/model.json");
  const nlohmann::json metadata = nlohmann::json::parse(model);
  EXPECT_EQ(metadata["swarm"], swarm);
  EXPECT_EQ(metadata["actions"], actions);
  const Result eval = run("eval --model " + root + " --episodes 5 --radius global");
  ASSERT_EQ(eval.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(eval.out)["globally_illegal_moves"], 0);
  EXPECT_EQ(run("eval --model " + root + " --swarm pivot2d --episodes 2").status, 2);
  EXPECT_NE(stderr_text().find(swarm), std::string::npos) << stderr_text();
  // rot ties its head to pivot2d's two actions: refused with the reason.
  EXPECT_EQ(run("train --swarm " + swarm + " --family rot --target " + target + " --steps 64 --quiet --out " + root + "-rot").status, 2);
  EXPECT_NE(stderr_text().find("use family cnn"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(root + "-rot"));
}

TEST(CliTrain, SlidingSquaresTrainAndEvaluateAndKeepTheirSwarm) { train_and_evaluate_other_swarm("slide2d", "line:4", 8); }

TEST(CliTrain, Pivot3dTrainsOnItsCubicLatticeAndEvaluates) {
  train_and_evaluate_other_swarm("pivot3d", "box:2x2x1", 6);
  std::ifstream model(::testing::TempDir() + "cubeswarm_cli_pivot3d_" + std::to_string(::getpid()) + "/model/model.json");
  EXPECT_EQ(nlohmann::json::parse(model)["dimension"], 3);
}

TEST(CliRepair, OneRowPerPerturbation) {
  const Result r = run("repair --model " + trained_dir() + " --perturb 1,3 --episodes 10");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["repairs"].size(), 2u);
  EXPECT_EQ(j["repairs"][0]["perturbation"], 1);
  EXPECT_EQ(j["repairs"][1]["perturbation"], 3);
  EXPECT_EQ(run("repair --model " + trained_dir() + " --perturb 0").status, 2);
}

TEST(CliMorph, WritesTheAnimationOrNothing) {
  const std::string svg = ::testing::TempDir() + "cubeswarm_morph_" + std::to_string(::getpid()) + ".svg";
  std::ofstream(::testing::TempDir() + "tee4.txt") << "###\n.#.\n";
  const Result r = run("morph --from " + ::testing::TempDir() + "tee4.txt --models " + trained_dir() + " --out " + svg);
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stages"].size(), 1u);
  EXPECT_EQ(j["frames"], j["stages"][0]["moves"].get<int>() + 1);
  EXPECT_TRUE(fs::exists(svg));
  fs::remove(svg);
  // A model for another number of cubes: an error, and no file.
  EXPECT_NE(run("morph --from line --models " + trained_dir() + " --out " + svg).status, 0);
  EXPECT_NE(stderr_text().find("cubes"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(svg));
  // A model for another swarm than the start shape's: an error naming the right --swarm, and no file.
  EXPECT_EQ(run("morph --swarm slide2d --from " + ::testing::TempDir() + "tee4.txt --models " + trained_dir() + " --out " + svg).status, 2);
  EXPECT_NE(stderr_text().find("--swarm pivot2d"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(svg));
}

// --- cubeswarm swarm and the stand-alone cube controller (lib/swarm, issue 12) ---

TEST(CliSwarm, GlobalVotingEqualsEvalMoveForMove) {
  // the swarm's rules against eval's --ties stale and --no-revisit walk
  for (const char* ties : {"", " --stale-ties", " --stale-ties --no-revisit"}) {
    const Result compared = run("swarm --model " + trained_dir() + " --episodes 20 --compare-eval" + ties);
    ASSERT_EQ(compared.status, 0) << stderr_text();
    const nlohmann::json out = nlohmann::json::parse(compared.out);
    const nlohmann::json& c = out["compare_eval"];
    EXPECT_EQ(c["episodes"], 20);
    EXPECT_EQ(c["identical"].get<int>() + c["splits"].get<int>(), 20);
    for (const auto& margin : c["margins_at_split"]) EXPECT_LT(margin.get<double>(), 1e-4) << ties;  // only near-ties part them
  }
  const Result r = run("swarm --model " + trained_dir() + " --episodes 20 --compare-eval");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_EQ(j["globally_illegal_moves"], 0);
  for (const char* key : {"success_rate", "moves_per_cube", "makespan_per_cube", "rounds_per_cube",
                          "messages_per_cube_per_decision", "bytes_per_cube_per_decision", "episodes"})
    EXPECT_TRUE(j.contains(key)) << key;
}

TEST(CliSwarm, LocalAndAsynchronousRunsAndTheirAnimation) {
  const std::string svg = temp_path("swarm.svg");
  const Result local = run("swarm --model " + trained_dir() + " --voting local --episodes 10 --out " + svg);
  ASSERT_EQ(local.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(local.out)["voting"], "local");
  EXPECT_NE(file_text(svg).find("<svg"), std::string::npos);
  const Result async = run("swarm --model " + trained_dir() + " --async --loss 0.01 --failed 1 --episodes 10");
  ASSERT_EQ(async.status, 0) << stderr_text();
  const nlohmann::json j = nlohmann::json::parse(async.out);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_EQ(j["globally_illegal_moves"], 0);
  EXPECT_GT(j["cube_steps"].get<long long>(), 0);
}

TEST(CliSwarm, BadOptionsAreUsageErrors) {
  const std::string m = " --model " + trained_dir();
  EXPECT_EQ(run("swarm" + m + " --voting both").status, 2);
  EXPECT_EQ(run("swarm" + m + " --loss 1").status, 2);
  EXPECT_EQ(run("swarm" + m + " --voting local --vote-distance 1").status, 2);
  EXPECT_EQ(run("swarm" + m + " --async --gate 1").status, 2);
  EXPECT_EQ(run("swarm" + m + " --voting local --compare-eval").status, 2);
  EXPECT_EQ(run("swarm --model /nonexistent").status, 1);
  EXPECT_EQ(run("swarm --help").status, 0);
}

// The controller binary computes what the policy command computes, links no LibTorch (static, no
// c10/torch/at symbols) and fits OPS-SAT's 10 MB with this model's weights.
TEST(CliSwarm, ControllerBinaryMatchesThePolicyWithoutLibTorch) {
  const std::string weights = temp_path("controller.bin");
  ASSERT_EQ(run("export-dense --model " + trained_dir() + "/model --format controller --out " + weights).status, 0);
  const std::string view = temp_path("view.jsonl");
  std::ofstream(view) << R"({"cells": [[1, 0], [1, 1], [0, 1]]})" << "\n" << "not json\n";
  FILE* pipe = popen((std::string(CUBE_CONTROLLER_BINARY) + " " + weights + " < " + view).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  EXPECT_EQ(WEXITSTATUS(pclose(pipe)), 2);  // the bad line was answered with an error
  std::istringstream lines(out);
  std::string first, second;
  std::getline(lines, first), std::getline(lines, second);
  const nlohmann::json mine = nlohmann::json::parse(first);
  EXPECT_TRUE(nlohmann::json::parse(second).contains("error"));
  const Result policy = run("policy --model " + trained_dir() + "/model", R"({"cells": [[0, 0], [1, 0], [1, 1], [0, 1]]})" "\n");
  ASSERT_EQ(policy.status, 0);
  const nlohmann::json want = nlohmann::json::parse(policy.out)["logits"][0];
  for (int d = 0; d < 2; ++d) EXPECT_NEAR(mine["logits"][d].get<double>(), want[d].get<double>(), 1e-5);
  FILE* nm = popen(("nm -C " + std::string(CUBE_CONTROLLER_BINARY) + " | grep -cE 'c10::|torch::|at::Tensor'").c_str(), "r");
  ASSERT_NE(nm, nullptr);
  char count[32] = {0};
  ASSERT_NE(fgets(count, sizeof count, nm), nullptr);
  pclose(nm);
  EXPECT_EQ(std::string(count), "0\n");
  FILE* ldd = popen(("ldd " + std::string(CUBE_CONTROLLER_BINARY) + " 2>&1").c_str(), "r");
  char kind[512] = {0};
  ASSERT_NE(fgets(kind, sizeof kind, ldd), nullptr);
  pclose(ldd);
#ifndef CUBESWARM_SANITIZED  // the sanitizer runtimes need a dynamic, larger binary (tools/CMakeLists.txt)
  EXPECT_NE(std::string(kind).find("not a dynamic executable"), std::string::npos) << kind;
  EXPECT_LT(fs::file_size(CUBE_CONTROLLER_BINARY) + fs::file_size(weights), 10u << 20);
#endif
}

// cube_controller keeps the JSON-lines contract of the cubeswarm commands.
TEST(CliSwarm, ControllerAnswersEveryLineWhateverItsBytes) {
  const std::string model = temp_path("model"), weights = temp_path("controller.bin");
  ASSERT_EQ(run("init-model --family cnn --channels 1,4,4 --out " + model).status, 0) << stderr_text();
  ASSERT_EQ(run("export-dense --model " + model + " --format controller --out " + weights).status, 0) << stderr_text();
  expect_every_line_answered(run_program(CUBE_CONTROLLER_BINARY, weights, hostile_json_lines(R"({"cells": [[1,0],[1,1]]})")),
                             "cube_controller");
}

}  // namespace
