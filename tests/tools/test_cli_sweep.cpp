// sweep and figures run as a user runs them: a grid of two tiny trainings on a 4-cube target.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"
#include "support/text.hpp"

namespace {
using namespace cubeswarm::testing;
using cubeswarm::testing::file_text;
namespace fs = std::filesystem;

struct Sweep {
  std::string root, grid, out;
};

// A grid of one target, one model and two seeds, run once with two jobs (shared by the tests).
const Sweep& finished_sweep() {
  static const Sweep sweep = [] {
    Sweep s;
    s.root = ::testing::TempDir() + "cubeswarm_cli_sweep_" + std::to_string(::getpid());
    fs::remove_all(s.root);
    fs::create_directories(s.root);
    std::ofstream(s.root + "/square.txt") << "##\n##\n";
    s.grid = s.root + "/grid.json";
    s.out = s.root + "/out";
    std::ofstream(s.grid) << R"({"targets": [")" << s.root << R"(/square.txt"], "seeds": [0, 1],
      "models": [{"family": "rot", "kernel": 3, "channels": [1, 8, 8]}], "steps": 256,
      "train": {"n_steps": 128, "batch_size": 32, "n_epochs": 2, "episode_steps": 30, "threads": 1},
      "eval": {"episodes": 10, "modes": ["greedy", "unstuck"]}, "repair": {"perturbations": [1, 2], "episodes": 5}})";
    const Result r = run("sweep --grid " + s.grid + " --out " + s.out + " --jobs 2 --quiet");
    EXPECT_EQ(r.status, 0) << stderr_text();
    return s;
  }();
  return sweep;
}

TEST(CliSweep, OneRowPerRunWithTheProtocolsColumns) {
  const Sweep& s = finished_sweep();
  const std::string csv = file_text(s.out + "/results.csv");
  std::stringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("target,cubes,family,kernel,channels,variant,memory,runs,layers,radius,parameters,seed,", 0), 0u) << header;
  for (const char* column : {"success_rate", "moves_per_cube", "optimal_ratio", "success_rate_unstuck",
                             "repair_moves_m1", "repair_moves_m2", "repair_ratio_m2"})
    EXPECT_NE(header.find(std::string(",") + column + ","), std::string::npos) << column;
  std::ifstream json_file(s.out + "/results.json");
  const nlohmann::json table = nlohmann::json::parse(json_file);
  EXPECT_EQ(table["runs_planned"], 2);
  ASSERT_EQ(table["rows"].size(), 2u);
  EXPECT_EQ(table["rows"][1]["seed"], 1);
  EXPECT_EQ(table["rows"][0]["channels"], "1-8-8");
  EXPECT_EQ(table["rows"][0]["globally_illegal_moves"], 0);
  for (const char* file : {"model/model.json", "metrics.csv", "eval-greedy.json", "eval-unstuck.json", "repair.json",
                           "result.json", "sweep.log"})
    EXPECT_TRUE(fs::exists(s.out + "/square/rot3-1-8-8/seed-0/" + file)) << file;
}

TEST(CliSweep, RerunningSkipsFinishedRuns) {
  const Sweep& s = finished_sweep();
  const std::string model = s.out + "/square/rot3-1-8-8/seed-1/model/model.pt";
  const auto written = fs::last_write_time(model);
  const Result r = run("sweep --grid " + s.grid + " --out " + s.out);
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_NE(stderr_text().find("2 already finished, 0 to run"), std::string::npos) << stderr_text();
  EXPECT_EQ(fs::last_write_time(model), written);
  EXPECT_EQ(nlohmann::json::parse(r.out)["runs_finished"], 2);
}

TEST(CliSweep, AnInterruptedEvaluationIsRedone) {
  const Sweep& s = finished_sweep();
  const std::string dir = s.out + "/square/rot3-1-8-8/seed-0";
  fs::remove(dir + "/result.json");
  fs::remove(dir + "/repair.json");
  const Result r = run("sweep --grid " + s.grid + " --out " + s.out + " --only 0 --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_TRUE(fs::exists(dir + "/repair.json"));
  EXPECT_TRUE(fs::exists(dir + "/result.json"));
}

TEST(CliSweep, EmitsASlurmArray) {
  const Sweep& s = finished_sweep();
  const std::string out = s.root + "/slurm-out";
  const Result r = run("sweep --grid " + s.grid + " --out " + out + " --emit slurm");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const std::string script = file_text(out + "/sweep.slurm");
  EXPECT_NE(script.find("#SBATCH --array=0-1\n"), std::string::npos) << script;
  EXPECT_NE(script.find("--only \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << script;
  EXPECT_TRUE(fs::is_directory(out + "/slurm"));
  EXPECT_FALSE(fs::exists(out + "/results.csv"));  // nothing ran
}

TEST(CliSweep, BadInputSaysWhatAndWhere) {
  const Sweep& s = finished_sweep();
  EXPECT_EQ(run("sweep --grid " + s.grid + " --out " + s.out + " --only 2").status, 2);
  EXPECT_NE(stderr_text().find("runs 0 to 1"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("sweep --grid " + s.grid + " --jobs 0").status, 2);
  EXPECT_EQ(run("sweep --grid " + s.grid + " --emit pbs").status, 2);
  const std::string bad = s.root + "/bad.json";
  std::ofstream(bad) << R"({"targets": ["line"], "seeds": [0], "models": [{"family": "cnn", "kernel": 3}]})";
  EXPECT_EQ(run("sweep --grid " + bad).status, 2);
  EXPECT_NE(stderr_text().find("models[0]"), std::string::npos) << stderr_text();
  std::ofstream(bad) << "{not json";
  EXPECT_EQ(run("sweep --grid " + bad).status, 2);
  EXPECT_NE(stderr_text().find("not valid JSON"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("sweep --help").status, 0);
}

TEST(CliSweep, ADirectoryHoldingAnotherRunIsNotOverwritten) {
  const Sweep& s = finished_sweep();
  const std::string other = s.root + "/other.json";
  std::string grid = file_text(s.grid);
  grid.replace(grid.find("\"n_epochs\": 2"), 13, "\"n_epochs\": 3");
  std::ofstream(other) << grid;
  const Result r = run("sweep --grid " + other + " --out " + s.out + " --only 0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(stderr_text().find("different training config (n_epochs is 2, the grid has 3)"), std::string::npos)
      << stderr_text();
}

TEST(CliSweep, AnExtensionGridSharesTheTableAndKeepsItsOwnSettings) {
  const Sweep& s = finished_sweep();
  const std::string out = s.root + "/study";
  fs::copy(s.out, out, fs::copy_options::recursive);
  const std::string extension = s.root + "/extension.json";
  std::string grid = file_text(s.grid);
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"\"seeds\": [0, 1]", "\"seeds\": [2]"},
                                 {"\"modes\": [\"greedy\", \"unstuck\"]", "\"modes\": [\"greedy\"]"},
                                 {"\"perturbations\": [1, 2]", "\"perturbations\": []"}}) {
    ASSERT_NE(grid.find(from), std::string::npos) << from;
    grid.replace(grid.find(from), from.size(), to);
  }
  std::ofstream(extension) << grid;
  const Result r = run("sweep --grid " + s.grid + "," + extension + " --out " + out + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_NE(stderr_text().find("3 runs planned, 2 already finished, 1 to run"), std::string::npos) << stderr_text();
  std::ifstream json_file(out + "/results.json");
  const nlohmann::json rows = nlohmann::json::parse(json_file)["rows"];
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2]["seed"], 2);
  EXPECT_TRUE(rows[0].contains("success_rate_unstuck") && rows[0].contains("repair_moves_m2"));
  EXPECT_FALSE(rows[2].contains("success_rate_unstuck") || rows[2].contains("repair_moves_m1"));
  EXPECT_FALSE(fs::exists(out + "/square/rot3-1-8-8/seed-2/repair.json"));
  // The figures take the mixed table (rows without repair columns included).
  const Result figures = run("figures --results " + out + "/results.json --out " + s.root + "/study-figures --morph none");
  EXPECT_EQ(figures.status, 0) << stderr_text();
  // The first grid alone still sees its own two runs finished.
  EXPECT_EQ(nlohmann::json::parse(run("sweep --grid " + s.grid + " --out " + out + " --collect").out)["runs_finished"], 2);
  // One directory in two grids is refused before anything runs.
  EXPECT_EQ(run("sweep --grid " + s.grid + "," + s.grid + " --out " + out).status, 2);
  EXPECT_NE(stderr_text().find("grids 1 and 2 both plan"), std::string::npos) << stderr_text();
}

TEST(CliFigures, DrawsFromTheResultsTable) {
  const Sweep& s = finished_sweep();
  const std::string figures = s.root + "/figures";
  const Result r = run("figures --results " + s.out + "/results.json --out " + figures + " --morph " + s.root + "/square.txt,square");
  ASSERT_EQ(r.status, 0) << stderr_text();
  const nlohmann::json written = nlohmann::json::parse(r.out)["written"];
  EXPECT_EQ(written.size(), 9u) << written;
  for (const char* name : {"fig4-success.svg", "fig5-return.svg", "fig6-repair.svg", "summary.md", "morph.svg"})
    EXPECT_TRUE(fs::exists(figures + "/" + name)) << name;
  EXPECT_NE(file_text(figures + "/summary.md").find("| square | rot3-1-8-8 | 1 | 2 |"), std::string::npos);
}

// Without the plotting tool (no such Python, or a Python without matplotlib) figures fails, says to run
// scripts/setup, and writes nothing.
TEST(CliFigures, WithoutThePlottingToolNothingIsWritten) {
  const Sweep& s = finished_sweep();
  const std::string without = s.root + "/python-without-matplotlib";
  std::ofstream(without) << "#!/bin/sh\nexec " CUBESWARM_PYTHON " -c 'import runpy, sys; sys.modules[\"matplotlib\"] = None; "
                            "sys.argv = sys.argv[1:]; runpy.run_path(sys.argv[0], run_name=\"__main__\")' \"$@\"\n";
  fs::permissions(without, fs::perms::owner_all);
  for (const std::string& python : {s.root + "/no-such-python", without}) {
    const std::string out = s.root + "/not-drawn";
    const Result r = run_program("CUBESWARM_PYTHON=" + python + " " CUBESWARM_BINARY,
                                 "figures --results " + s.out + "/results.json --out " + out + " --morph none");
    EXPECT_EQ(r.status, 1) << python;
    EXPECT_NE(stderr_text().find("run scripts/setup"), std::string::npos) << stderr_text();
    EXPECT_FALSE(fs::exists(out)) << python;
  }
}

// --swarm and --scaling are the script's: its files, its errors.
TEST(CliFigures, TheFiguresAgainstNComeFromTheScript) {
  const Sweep& s = finished_sweep();
  const std::string dir = s.root + "/swarm-results", out = s.root + "/swarm-figures";
  fs::create_directories(dir);
  for (int n : {16, 25})
    std::ofstream(dir + "/scale-line" + std::to_string(n) + ".json")
        << nlohmann::json{{"target", "line:" + std::to_string(n)}, {"cubes", n}, {"voting", "local"},
                          {"moves_per_round", 2.0}, {"success_rate", 0.5}, {"makespan_ratio", 0.6}};
  const Result r = run("figures --swarm " + dir + " --out " + out);
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(nlohmann::json::parse(r.out)["written"], nlohmann::json::array({out + "/swarm-parallelism.svg"}));
  EXPECT_NE(file_text(out + "/swarm-parallelism.svg").find("line, local voting"), std::string::npos);
  // The sweep's 4-cube rows never leave the exact solver's sizes: nothing to draw against N.
  EXPECT_EQ(run("figures --scaling --results " + s.out + "/results.json --out " + s.root + "/scale").status, 1);
  EXPECT_NE(stderr_text().find("no rows to draw against N"), std::string::npos) << stderr_text();
}

TEST(CliFigures, BadResultsSayWhat) {
  const Sweep& s = finished_sweep();
  const std::string bad = s.root + "/not-results.json";
  std::ofstream(bad) << R"({"runs": []})";
  EXPECT_EQ(run("figures --results " + bad + " --out " + s.root + "/never").status, 1);
  EXPECT_NE(stderr_text().find("no \"rows\" array"), std::string::npos) << stderr_text();
  EXPECT_FALSE(fs::exists(s.root + "/never"));
  EXPECT_EQ(run("figures --results " + s.out + "/results.json --morph line").status, 2);
}

}  // namespace
