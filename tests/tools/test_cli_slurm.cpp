// `cubeswarm sweep --emit slurm` on a real Slurm: scripts/slurm_local starts munged, slurmctld and one
// slurmd on loopback, the emitted job array runs to the end under sbatch, and the collected table
// equals the same grid run with --jobs 2 (apart from wall time and the run directories' prefix).
// Label "slurm"; skipped when slurm-wlm and munge are not installed or the daemons cannot start.
#include <filesystem>
#include <fstream>

#include "support/cli_runner.hpp"
#include "support/text.hpp"

namespace {
using namespace cubeswarm::testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// `command` through the shell with its output in `log`; its exit status.
int shell(const std::string& command, const std::string& log) {
  const int raw = std::system((command + " > " + log + " 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// The rows without what differs between two ways of running the same grid.
nlohmann::json comparable_rows(const std::string& results_json) {
  std::ifstream in(results_json);
  nlohmann::json table = nlohmann::json::parse(in);
  for (nlohmann::json& row : table["rows"]) {
    row.erase("train_seconds");
    const std::string dir = row["dir"];
    row["dir"] = dir.substr(dir.find("/out/") + 5);  // relative to the sweep's --out
  }
  return table;
}

class LocalSlurm : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* daemon : {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/bin/sbatch"})
      if (!fs::exists(daemon)) GTEST_SKIP() << daemon << " not installed (Debian: apt-get install slurm-wlm munge)";
    root_ = ::testing::TempDir() + "cubeswarm_slurm_" + std::to_string(::getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
    // Its own state directory and ports, so that a cluster started by hand is left alone.
    env_ = "CUBESWARM_SLURM_DIR=" + root_ + "/cluster CUBESWARM_SLURM_PORT=16837 ";
    const auto start = Clock::now();
    if (shell(env_ + std::string(CUBESWARM_SOURCE_DIR) + "/scripts/slurm_local start", root_ + "/start.log") != 0)
      GTEST_SKIP() << "scripts/slurm_local could not start a local cluster: " << file_text(root_ + "/start.log");
    started_ = true;
    std::cout << "[slurm] cluster started in " << seconds_since(start) << " s\n";
    env_ += "SLURM_CONF=" + root_ + "/cluster/slurm.conf ";
  }
  void TearDown() override {
    if (started_) shell(env_ + std::string(CUBESWARM_SOURCE_DIR) + "/scripts/slurm_local stop", root_ + "/stop.log");
    if (!HasFailure() && !root_.empty()) fs::remove_all(root_);
  }
  std::string root_, env_;
  bool started_ = false;
};

TEST_F(LocalSlurm, EmittedJobArrayRunsAndItsTableEqualsTheParallelRun) {
  std::ofstream(root_ + "/square.txt") << "##\n##\n";
  std::ofstream(root_ + "/ell.txt") << "#.\n#.\n##\n";
  const std::string grid = root_ + "/grid.json";
  std::ofstream(grid) << R"({"targets": [")" << root_ << R"(/square.txt", ")" << root_ << R"(/ell.txt"], "seeds": [3],
    "models": [{"family": "rot", "kernel": 3, "channels": [1, 8, 8]}], "steps": 256,
    "train": {"n_steps": 64, "num_envs": 2, "batch_size": 32, "n_epochs": 2, "episode_steps": 30, "threads": 1},
    "eval": {"episodes": 20, "modes": ["greedy", "unstuck"]}, "repair": {"perturbations": [1], "episodes": 10}})";
  const std::string slurm_out = root_ + "/slurm/out", jobs_out = root_ + "/jobs/out";

  const Result emitted = run("sweep --grid " + grid + " --out " + slurm_out + " --emit slurm");
  ASSERT_EQ(emitted.status, 0) << stderr_text();
  const std::string script = slurm_out + "/sweep.slurm";
  EXPECT_NE(file_text(script).find("#SBATCH --array=0-1"), std::string::npos) << file_text(script);

  auto start = Clock::now();
  // --wait: sbatch returns when every task of the array has ended, with the highest exit status.
  const int submitted = shell(env_ + "timeout 600 sbatch --wait " + script, root_ + "/sbatch.log");
  const double array_seconds = seconds_since(start);
  std::string task_logs;
  for (const auto& entry : fs::directory_iterator(slurm_out + "/slurm")) task_logs += file_text(entry.path().string());
  ASSERT_EQ(submitted, 0) << file_text(root_ + "/sbatch.log") << task_logs;
  EXPECT_EQ(std::distance(fs::directory_iterator(slurm_out + "/slurm"), fs::directory_iterator()), 2) << "one log per task";

  const Result collected = run("sweep --grid " + grid + " --out " + slurm_out + " --collect");
  ASSERT_EQ(collected.status, 0) << stderr_text();
  start = Clock::now();
  const Result parallel = run("sweep --grid " + grid + " --out " + jobs_out + " --jobs 2 --quiet");
  const double jobs_seconds = seconds_since(start);
  ASSERT_EQ(parallel.status, 0) << stderr_text();
  std::cout << "[slurm] array of 2 runs: " << array_seconds << " s under sbatch, " << jobs_seconds << " s with --jobs 2\n";

  const nlohmann::json slurm_table = comparable_rows(slurm_out + "/results.json");
  EXPECT_EQ(slurm_table["runs_finished"], 2);
  EXPECT_EQ(slurm_table, comparable_rows(jobs_out + "/results.json"));
}

}  // namespace
