// cubeswarm sweep: a grid of trainings and evaluations (the paper's study), resumable, in parallel
// child processes or as a Slurm job array, with one results table.
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "cubeswarm/cli.hpp"
#include "study/sweep.hpp"

extern char** environ;

namespace cubeswarm {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string format_minutes(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f min", seconds / 60);
  return buf;
}

// Runs the unfinished runs, `jobs` at a time, and keeps the results table current. Returns the
// indices of the runs that failed.
class SweepDriver {
 public:
  SweepDriver(std::vector<study::SweepRun> runs, std::string out_dir, bool quiet)
      : runs_(std::move(runs)), out_dir_(std::move(out_dir)), quiet_(quiet) {}

  std::vector<int> run_all(int jobs, const std::vector<std::string>& child_command) {
    std::vector<int> pending;
    for (const study::SweepRun& run : runs_)
      if (!study::run_finished(run)) pending.push_back(run.index);
    std::fprintf(stderr, "[sweep] %zu runs planned, %zu already finished, %zu to run with %d job%s\n", runs_.size(),
                 runs_.size() - pending.size(), pending.size(), jobs, jobs == 1 ? "" : "s");
    write_table();
    remaining_ = int(pending.size());
    start_ = Clock::now();
    if (jobs == 1) {
      for (int index : pending) {
        bool ok = true;
        try {
          study::execute_run(runs_[index], !quiet_);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "[sweep] run %d (%s) failed: %s\n", index, runs_[index].dir.c_str(), e.what());
          ok = false;
        }
        finish(index, ok, 1);
      }
    } else {
      std::map<pid_t, int> running;
      std::size_t next = 0;
      while (next < pending.size() || !running.empty()) {
        while (next < pending.size() && int(running.size()) < jobs) {
          const int index = pending[next++];
          running[spawn_child(child_command, index)] = index;
        }
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) throw std::runtime_error("waitpid failed while running the sweep");
        const auto it = running.find(pid);
        if (it == running.end()) continue;
        const int index = it->second;
        running.erase(it);
        const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        if (!ok)
          std::fprintf(stderr, "[sweep] run %d failed (%s); its log: %s/sweep.log\n", index,
                       WIFEXITED(status) ? ("exit status " + std::to_string(WEXITSTATUS(status))).c_str() : "killed",
                       runs_[index].dir.c_str());
        finish(index, ok, jobs);
      }
    }
    return failed_;
  }

  void write_table() {
    const std::vector<nlohmann::ordered_json> rows = study::collect_results(runs_);
    study::write_results(out_dir_, rows, int(runs_.size()));
    finished_runs_ = rows.size();
  }

  /// The rows of the table written last.
  std::size_t finished_runs() const { return finished_runs_; }

 private:
  // `child_command --only INDEX`, its output appended to the run's sweep.log.
  pid_t spawn_child(const std::vector<std::string>& command, int index) {
    const study::SweepRun& run = runs_[index];
    fs::create_directories(run.dir);
    const std::string log = run.dir + "/sweep.log";
    std::vector<std::string> args = command;
    args.push_back("--only");
    args.push_back(std::to_string(index));
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t driver = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("cannot start " + command.front() + ": " + std::strerror(errno));
    if (pid == 0) {  // only async-signal-safe calls until exec
      // A child must not outlive a killed driver: it would go on writing the run directory that the
      // rerun's own child for the same run then writes too.
      if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != driver) ::_exit(127);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0 || ::dup2(fd, STDERR_FILENO) < 0) ::_exit(127);
      // The running binary itself, even when a rebuild has replaced the file at its path meanwhile.
      ::execve("/proc/self/exe", argv.data(), environ);
      const char message[] = "[sweep] cannot execute /proc/self/exe\n";
      [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
      ::_exit(127);
    }
    std::fprintf(stderr, "[sweep] run %d started: %s (log %s)\n", index, run.dir.c_str(), log.c_str());
    return pid;
  }

  void finish(int index, bool ok, int jobs) {
    --remaining_;
    ++done_;
    if (!ok) failed_.push_back(index);
    write_table();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string outcome = "failed";
    const std::vector<nlohmann::ordered_json> rows =
        ok ? study::collect_results({runs_[index]}) : std::vector<nlohmann::ordered_json>{};
    if (!rows.empty()) {
      const nlohmann::ordered_json& row = rows.front();
      char buf[160];
      std::snprintf(buf, sizeof buf, "success %.1f%%, %s moves/cube, %s× optimum", 100 * row["success_rate"].get<double>(),
                    row["moves_per_cube"].is_number() ? std::to_string(row["moves_per_cube"].get<double>()).substr(0, 4).c_str() : "-",
                    row["optimal_ratio"].is_number() ? std::to_string(row["optimal_ratio"].get<double>()).substr(0, 4).c_str() : "-");
      outcome = buf;
    }
    // Wall time per finished run with `jobs` running at once, so the ETA is the wall time to go.
    std::fprintf(stderr, "[sweep] %d done, %d to go | %s per run (%d at a time) | ETA %s | run %d (%s): %s\n", done_,
                 remaining_, format_minutes(elapsed / done_).c_str(), jobs, format_minutes(elapsed / done_ * remaining_).c_str(),
                 index, runs_[index].dir.c_str(), outcome.c_str());
  }

  std::vector<study::SweepRun> runs_;
  std::string out_dir_;
  bool quiet_;
  Clock::time_point start_;
  int remaining_ = 0, done_ = 0;
  std::size_t finished_runs_ = 0;
  std::vector<int> failed_;
};

int run_sweep(int argc, char** argv) {
  cli::ArgParser args(
      "sweep",
      "Trains and evaluates every (target × model × seed) of a grid file, each run in OUT/<target>/<model>/seed-S\n"
      "(model, config.json, metrics.csv, eval-<mode>.json, repair.json, result.json), and keeps OUT/results.csv\n"
      "and OUT/results.json current: one row per finished run with target, family, kernel, channels, seed,\n"
      "success_rate, moves_per_cube, optimal_ratio, repair columns and more (see docs/RESULTS.md). Runs that\n"
      "are finished are skipped and interrupted trainings resume from their checkpoints, so rerunning the same\n"
      "command continues the sweep. Grid keys: targets, models, seeds (required), steps, train, eval, repair\n"
      "(configs/sweep-*.json are examples). Several grids (a first grid and its extension) are run one after\n"
      "the other into one table; each run is evaluated with its own grid's settings. Prints a JSON summary on\n"
      "stdout.",
      {{"grid", "FILE.json[,FILE.json…]", "the grid, or several grids sharing one table (runs numbered in order)"},
       {"out", "DIR", "where the runs and the results table go", "runs/sweep"},
       {"jobs", "J", "runs at a time, each in its own process (set the grid's train.threads to match)", "1"},
       {"only", "I", "run only run I of the plan (what each parallel job and Slurm task does); no table"},
       {"collect", "", "write the results table from the finished runs, run nothing"},
       {"emit", "slurm", "write OUT/sweep.slurm, a Slurm job-array script for the grid, instead of running it"},
       {"resume", "", "what a sweep always does (finished runs skipped, interrupted ones resumed); accepted as train's"},
       {"quiet", "", "no training progress lines (the sweep's own lines stay)"}});
  if (!args.parse(argc, argv)) return 0;
  const std::string grid_list = args.get("grid"), out_dir = args.get("out");
  std::vector<std::string> grid_paths;
  std::vector<study::SweepGrid> grids;
  std::stringstream list(grid_list);
  for (std::string path; std::getline(list, path, ',');) {
    if (path.empty()) throw cli::UsageError("--grid " + grid_list + ": an empty file name in the list");
    try {
      grids.push_back(study::sweep_grid_from_json(nlohmann::json::parse(cli::read_file(path))));
    } catch (const nlohmann::json::exception& e) {
      throw cli::UsageError("--grid " + path + " is not valid JSON: " + e.what());
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError("--grid " + path + ": " + e.what());
    }
    grid_paths.push_back(path);
  }
  std::vector<study::SweepRun> runs;
  try {
    runs = study::plan_sweep(grids, out_dir);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError("--grid " + grid_list + ": " + e.what());
  }
  const int jobs = int(args.get_int("jobs"));
  if (jobs < 1) throw cli::UsageError("--jobs must be at least 1");

  if (auto only = args.get_optional("only")) {
    const long long index = args.get_int("only");
    if (index < 0 || index >= (long long)runs.size())
      throw cli::UsageError("--only " + *only + ": the grid has runs 0 to " + std::to_string(runs.size() - 1));
    if (!study::run_finished(runs[index])) study::execute_run(runs[index], !args.has("quiet"));
    std::cout << nlohmann::json{{"run", index}, {"dir", runs[index].dir}}.dump() << "\n";
    return 0;
  }

  const std::string self = fs::read_symlink("/proc/self/exe").string();
  if (args.has("emit")) {
    if (args.get("emit") != "slurm") throw cli::UsageError("--emit: only 'slurm' is supported, got '" + args.get("emit") + "'");
    // Absolute paths: Slurm tasks may start elsewhere.
    std::string line;
    std::string absolute_grids;
    for (const std::string& path : grid_paths) absolute_grids += (absolute_grids.empty() ? "" : ",") + fs::absolute(path).string();
    for (const std::string& part : {self, std::string("sweep"), std::string("--grid"), absolute_grids,
                                    std::string("--out"), fs::absolute(out_dir).string()})
      line += (line.empty() ? "" : " ") + shell_quoted(part);
    int threads = 1;  // the CPUs of the widest run
    for (const study::SweepRun& run : runs) threads = std::max(threads, run.config.threads);
    fs::create_directories(out_dir + "/slurm");
    const std::string script = out_dir + "/sweep.slurm";
    cli::write_file_atomically(script, study::slurm_script(line, fs::absolute(out_dir).string(), int(runs.size()), threads));
    std::cout << nlohmann::json{{"script", script}, {"runs", runs.size()}, {"submit", "sbatch " + script}}.dump() << "\n";
    return 0;
  }

  // Children run in this working directory, so the paths stay as given (and rows keep relative dirs).
  std::vector<std::string> command = {self, "sweep", "--grid", grid_list, "--out", out_dir};
  if (args.has("quiet")) command.push_back("--quiet");
  SweepDriver driver(runs, out_dir, args.has("quiet"));
  std::vector<int> failed;
  if (args.has("collect")) driver.write_table();
  else failed = driver.run_all(jobs, command);
  std::cout << nlohmann::json{{"runs_planned", runs.size()},
                              {"runs_finished", driver.finished_runs()},
                              {"failed_runs", failed},
                              {"results", out_dir + "/results.csv"}}
                   .dump()
            << "\n";
  return failed.empty() ? 0 : 1;
}

const bool registered =
    cli::register_command({"sweep", "train and evaluate a grid of settings (the paper's study), resumable", run_sweep});

}  // namespace
}  // namespace cubeswarm
