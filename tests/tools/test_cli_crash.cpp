// train and sweep killed with SIGKILL at random moments (a seeded schedule: before the first
// checkpoint, while a checkpoint is being written, anywhere) and rerun with --resume until they finish
// end exactly where an uninterrupted run ends: every file byte for byte (model, checkpoints,
// config.json, evaluations), metrics.csv and the results table apart from their wall-time columns.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/child_process.hpp"
#include "support/text.hpp"

namespace {
using namespace cubeswarm::testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

std::string fresh_root(const std::string& name) {
  const std::string root = ::testing::TempDir() + "cubeswarm_crash_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root + "/square.txt") << "##\n##\n";
  return root;
}

// What a kill may leave behind besides finished files: write_file_atomically's "F.tmp.PID",
// save_model's "model.tmp-PID" and "model.old-PID". Never read by a run.
bool is_temporary(const fs::path& path) {
  const std::string name = path.filename().string();
  return name.find(".tmp.") != std::string::npos || name.find(".tmp-") != std::string::npos ||
         name.find(".old-") != std::string::npos;
}

bool under_temporary(const fs::path& relative) {
  for (const fs::path& part : relative)
    if (is_temporary(part)) return true;
  return false;
}

// Wall-time columns: they differ between any two runs.
bool is_time_column(const std::string& name) {
  auto ends_with = [&](const std::string& suffix) {
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends_with("seconds") || ends_with("per_second");
}

// metrics.csv without its time columns: one string per row.
std::vector<std::string> metrics_without_time(const std::string& path) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::vector<bool> keep;
  std::string header;
  for (std::stringstream ss(line); std::getline(ss, cell, ',');) {
    keep.push_back(!is_time_column(cell));
    if (keep.back()) header += cell + ",";
  }
  std::vector<std::string> rows = {header};
  while (std::getline(in, line)) {
    std::string row;
    std::size_t c = 0;
    for (std::stringstream ss(line); std::getline(ss, cell, ','); ++c)
      if (c < keep.size() && keep[c]) row += cell + ",";
    rows.push_back(row);
  }
  return rows;
}

void erase_time_columns(nlohmann::json& row) {
  for (auto it = row.begin(); it != row.end();) it = is_time_column(it.key()) ? row.erase(it) : std::next(it);
}

// A results table (results.json) or a run's result.json without its time columns.
nlohmann::json results_without_time(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json table = nlohmann::json::parse(in);
  if (table.contains("row")) erase_time_columns(table["row"]);
  for (nlohmann::json& row : table["rows"]) erase_time_columns(row);
  return table;
}

// The tensors of a LibTorch archive (a zip of stored entries; ".../data/N" hold the tensors' bytes).
// optimizer.pt is compared by them alone: LibTorch names Adam's per-parameter state by the tensor's
// address in memory, which differs between any two processes, resumed or not.
std::string archive_tensors(const std::string& zip) {
  std::string tensors;
  auto u16 = [&](std::size_t at) { return std::size_t(std::uint8_t(zip[at])) | std::size_t(std::uint8_t(zip[at + 1])) << 8; };
  auto u32 = [&](std::size_t at) { return u16(at) | u16(at + 2) << 16; };
  for (std::size_t at = 0; at + 30 <= zip.size() && u32(at) == 0x04034b50;) {  // local file headers
    const std::size_t size = u32(at + 18), name_length = u16(at + 26), extra_length = u16(at + 28);
    const std::string name = zip.substr(at + 30, name_length);
    const std::size_t data = at + 30 + name_length + extra_length;
    if (name.find("/data/") != std::string::npos) tensors += name + ":" + zip.substr(data, size) + "\n";
    at = data + size;
  }
  return tensors;
}

// Every file under dir by relative path, temporaries and logs left out; metrics.csv and the results
// table are compared without their time columns.
std::map<std::string, std::string> comparable_files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const fs::path relative = fs::relative(entry.path(), dir);
    if (!entry.is_regular_file() || under_temporary(relative) || relative.extension() == ".log") continue;
    const std::string name = relative.filename().string();
    if (name == "metrics.csv") {
      std::string rows;
      for (const std::string& row : metrics_without_time(entry.path().string())) rows += row + "\n";
      files[relative.string()] = rows;
    } else if (name == "results.json" || name == "result.json") {
      files[relative.string()] = results_without_time(entry.path().string()).dump(1);
    } else if (name == "optimizer.pt") {
      files[relative.string()] = archive_tensors(file_text(entry.path().string()));
      EXPECT_FALSE(files[relative.string()].empty()) << relative << " holds no tensors";
    } else if (name == "results.csv") {
      continue;  // the same rows as results.json, whose time columns are dropped by name
    } else {
      files[relative.string()] = file_text(entry.path().string());
    }
  }
  return files;
}

void expect_same_files(const std::string& expected_dir, const std::string& actual_dir) {
  const auto expected = comparable_files(expected_dir), actual = comparable_files(actual_dir);
  std::set<std::string> names;
  for (const auto& [name, text] : expected) names.insert(name);
  for (const auto& [name, text] : actual) names.insert(name);
  for (const std::string& name : names) {
    ASSERT_TRUE(expected.count(name)) << name << " only in the killed and resumed run";
    ASSERT_TRUE(actual.count(name)) << name << " missing from the killed and resumed run";
    EXPECT_TRUE(expected.at(name) == actual.at(name)) << name << " differs";
  }
  EXPECT_GT(expected.size(), 10u) << "nothing much compared";
}

// The temporaries inside checkpoints/: one appears while a checkpoint file is being written.
std::set<std::string> checkpoint_temporaries(const std::string& run_dir) {
  std::set<std::string> found;
  std::error_code error;  // files come and go while the run writes
  for (auto it = fs::recursive_directory_iterator(run_dir + "/checkpoints", error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error))
    if (is_temporary(it->path())) found.insert(it->path().string());
  return found;
}

std::string latest_checkpoint(const std::string& run_dir) {
  std::string name = file_text(run_dir + "/checkpoints/latest");
  while (!name.empty() && name.back() == '\n') name.pop_back();
  return name;
}

// True when a checkpoint directory newer than `latest` exists: the kill came while one was written.
bool checkpoint_half_written(const std::string& run_dir) {
  const std::string latest = latest_checkpoint(run_dir);
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(run_dir + "/checkpoints", error))
    if (entry.is_directory() && entry.path().filename().string() > latest) return true;
  return false;
}

// True when every training directory holds its final model (training writes model/ at its end).
bool all_trained(const std::vector<std::string>& run_dirs) {
  return std::all_of(run_dirs.begin(), run_dirs.end(),
                     [](const std::string& dir) { return fs::exists(dir + "/model/model.json"); });
}

struct KillCount {
  int kills = 0, before_first_checkpoint = 0, mid_checkpoint = 0, finished_first = 0;
  std::string summary() const {
    return std::to_string(kills) + " kills (" + std::to_string(before_first_checkpoint) + " before the first checkpoint, " +
           std::to_string(mid_checkpoint) + " while a checkpoint was half written), " + std::to_string(finished_first) +
           " attempts finished before their kill";
  }
};

// `attempts` runs of `args` (the first without --resume), each SIGKILLed on the seeded schedule:
// attempt 0 early in the run, odd attempts as soon as a checkpoint file is being written (once every run
// is trained, at their delay), the others after a delay uniform over 60% of the uninterrupted run's
// duration (a resumed attempt has less left to do; over all of it, later ones often finished first under
// load). Then --resume until a run finishes.
// `run_dirs` are the training directories whose checkpoints the schedule watches and classifies.
KillCount run_with_kills(const std::vector<std::string>& args, const std::string& cwd, const std::vector<std::string>& run_dirs,
                         Seconds uninterrupted, int attempts, unsigned seed, bool has_children) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> fraction(0, 1);
  std::vector<std::string> resumed = args;
  resumed.push_back("--resume");
  KillCount count;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const double delay = (attempt == 0 ? 0.3 : 0.6) * fraction(random) * uninterrupted.count();
    std::set<std::string> known_temporaries;
    for (const std::string& dir : run_dirs)
      for (const std::string& t : checkpoint_temporaries(dir)) known_temporaries.insert(t);
    ChildProcess child(CUBESWARM_BINARY, attempt == 0 ? args : resumed, cwd, cwd + "/run.log");
    const auto start = Clock::now();
    const bool at_checkpoint = attempt % 2 == 1;
    const Exit exit = child.wait_or_kill_when([&] {
      // Once every run has its model, no checkpoint will come (a sweep evaluating, writing the table):
      // odd attempts then die at the delay too, instead of always finishing uninterrupted.
      if (!at_checkpoint || all_trained(run_dirs)) return Seconds(Clock::now() - start).count() >= delay;
      for (const std::string& dir : run_dirs)
        for (const std::string& t : checkpoint_temporaries(dir))
          if (!known_temporaries.count(t)) return true;
      return false;
    });
    if (has_children) {
      EXPECT_TRUE(child.group_gone_within(Seconds(10))) << "a child of the killed sweep lives on";
    }
    if (exit.signal != SIGKILL) {
      EXPECT_EQ(exit.status, 0) << "attempt " << attempt << " failed: " << file_text(cwd + "/run.log");
      ++count.finished_first;
      continue;
    }
    ++count.kills;
    bool any_checkpoint = false, half_written = false;
    for (const std::string& dir : run_dirs) {
      any_checkpoint |= fs::exists(dir + "/checkpoints/latest");
      half_written |= checkpoint_half_written(dir);
    }
    count.before_first_checkpoint += !any_checkpoint;
    count.mid_checkpoint += half_written;
  }
  ChildProcess last(CUBESWARM_BINARY, resumed, cwd, cwd + "/run.log");
  const Exit exit = last.wait();
  EXPECT_EQ(exit.status, 0) << file_text(cwd + "/run.log");
  return count;
}

Seconds run_uninterrupted(const std::vector<std::string>& args, const std::string& cwd) {
  const auto start = Clock::now();
  ChildProcess child(CUBESWARM_BINARY, args, cwd, cwd + "/run.log");
  EXPECT_EQ(child.wait().status, 0) << file_text(cwd + "/run.log");
  return Clock::now() - start;
}

// A 4-cube square, 16 updates of 64 steps, a checkpoint after every update.
std::vector<std::string> tiny_train(const std::string& root) {
  std::ofstream(root + "/config.json") << R"({"target": ")" << root << R"(/square.txt", "model": {"family": "rot",
    "kernel": 3, "channels": [1, 8, 8]}, "num_envs": 2, "n_steps": 32, "batch_size": 32, "n_epochs": 2,
    "episode_steps": 30, "total_steps": 1024, "threads": 1, "checkpoint_every": 1})";
  return {"train", "--config", root + "/config.json", "--out", "run", "--quiet"};
}

TEST(CrashSafety, TrainKilledAtRandomMomentsEndsAsAnUninterruptedRun) {
  const std::string root = fresh_root("train");
  const std::vector<std::string> args = tiny_train(root);
  fs::create_directories(root + "/straight");
  fs::create_directories(root + "/killed");
  const Seconds uninterrupted = run_uninterrupted(args, root + "/straight");
  const KillCount count = run_with_kills(args, root + "/killed", {root + "/killed/run"}, uninterrupted, 10, 14, false);
  std::cout << "[crash] train: " << count.summary() << "\n";
  RecordProperty("kills", count.kills);
  EXPECT_GE(count.kills, 5) << count.summary();
  EXPECT_GE(count.before_first_checkpoint + count.mid_checkpoint, 1) << count.summary();
  expect_same_files(root + "/straight/run", root + "/killed/run");
  fs::remove_all(root);
}

// Two runs with two jobs: the driver is killed (its children die with it) while runs train, evaluate,
// run the repair test or the table is written.
TEST(CrashSafety, SweepKilledAtRandomMomentsEndsWithTheUninterruptedTable) {
  const std::string root = fresh_root("sweep");
  std::ofstream(root + "/grid.json") << R"({"targets": [")" << root << R"(/square.txt"], "seeds": [0, 1],
    "models": [{"family": "rot", "kernel": 3, "channels": [1, 8, 8]}], "steps": 512,
    "train": {"num_envs": 2, "n_steps": 32, "batch_size": 32, "n_epochs": 2, "episode_steps": 30, "threads": 1,
              "checkpoint_every": 1},
    "eval": {"episodes": 20, "modes": ["greedy", "unstuck"]}, "repair": {"perturbations": [1, 2], "episodes": 10}})";
  // The same relative --out in both places, so that the table's dir column agrees.
  const std::vector<std::string> args = {"sweep", "--grid", root + "/grid.json", "--out", "out", "--jobs", "2", "--quiet"};
  fs::create_directories(root + "/straight");
  fs::create_directories(root + "/killed");
  const Seconds uninterrupted = run_uninterrupted(args, root + "/straight");
  const std::string runs = root + "/killed/out/square/rot3-1-8-8/";
  const KillCount count =
      run_with_kills(args, root + "/killed", {runs + "seed-0", runs + "seed-1"}, uninterrupted, 8, 1014, true);
  std::cout << "[crash] sweep: " << count.summary() << "\n";
  RecordProperty("kills", count.kills);
  EXPECT_GE(count.kills, 4) << count.summary();
  expect_same_files(root + "/straight/out", root + "/killed/out");
  const nlohmann::json table = results_without_time(root + "/killed/out/results.json");
  EXPECT_EQ(table["runs_finished"], 2);
  fs::remove_all(root);
}

}  // namespace
