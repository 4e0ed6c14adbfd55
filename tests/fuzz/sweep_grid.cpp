// Sweep grids (sweep --grid): study::sweep_grid_from_json and the plan made from it (study::plan_sweep).
// Contract: std::invalid_argument naming the field. Checked for every accepted grid: it plans one run
// per target × model × seed, each in its own directory, and every planned run's training config
// passes validate (a grid that parses never fails later at training time for its config).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "study/sweep.hpp"

namespace {
using namespace cubeswarm;
using fuzz::require;

// Target files are fuzz_target_file's; a target naming a path could read any file (or /dev/zero
// forever), so grids naming one are skipped and targets resolve in an empty working directory.
bool names_a_path(const nlohmann::json& grid) {
  if (!grid.is_object() || !grid.contains("targets") || !grid["targets"].is_array()) return false;
  for (const nlohmann::json& t : grid["targets"])
    if (t.is_string() && t.get<std::string>().find('/') != std::string::npos) return true;
  return false;
}

void check(const nlohmann::json& j) {
  const study::SweepGrid grid = study::sweep_grid_from_json(j);
  const std::vector<study::SweepRun> runs = study::plan_sweep({grid}, "out");
  require(runs.size() == grid.targets.size() * grid.models.size() * grid.seeds.size(),
          std::to_string(runs.size()) + " runs planned for the grid's targets × models × seeds");
  std::set<std::string> dirs;
  for (const study::SweepRun& run : runs) {
    require(dirs.insert(run.dir).second, "two runs share the directory " + run.dir);
    try {
      ppo::validate(run.config);
    } catch (const std::invalid_argument& e) {
      fuzz::fail("the grid was accepted, its run " + run.dir + " is not: " + e.what());
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / ("fuzz_sweep_grid." + std::to_string(::getpid()));
  std::filesystem::create_directories(empty);
  std::filesystem::current_path(empty);
  std::atexit([] { std::error_code ignored; std::filesystem::remove_all(std::filesystem::current_path(), ignored); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json grid = nlohmann::json::parse(data, data + size, nullptr, false);
  if (grid.is_discarded() || names_a_path(grid)) return 0;
  fuzz::documented_errors_only<std::invalid_argument>([&] { check(grid); });
  return 0;
}
