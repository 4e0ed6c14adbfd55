// Checkpoints (train --resume): ppo::load_latest_checkpoint and what the trainer reads back with it
// (StartCurriculum::load_state, the greedy shadow VecEnv::load_state, read_metrics_csv). A real
// checkpoint of a small line run is saved at start-up; the first byte picks the file the rest replaces
// ((byte - '0') mod 9: '0' latest, '1' state.json, '2' environments.txt, '3' curriculum.txt,
// '4' greedy-environments.txt, '5' model.pt, '6' optimizer.pt, '7' generator.pt, '8' metrics.csv).
// Contract: std::runtime_error (checkpoint, metrics) or std::invalid_argument (VecEnv, curriculum
// state). Checked for every accepted checkpoint: the restored environments step on.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "env/vec_env.hpp"
#include "fuzz/fuzz_support.hpp"
#include "gnn/policy_net.hpp"
#include "ppo/checkpoint.hpp"
#include "ppo/metrics.hpp"
#include "ppo/start_curriculum.hpp"

namespace {
using namespace cubeswarm;
namespace fs = std::filesystem;
using fuzz::require;

constexpr int kEnvironments = 2;
const char* const kFiles[] = {"latest",          "state.json",          "environments.txt",
                              "curriculum.txt",  "greedy-environments.txt", "model.pt",
                              "optimizer.pt",    "generator.pt",        "metrics.csv"};

// What a resumed training run holds, built as train() builds it.
struct Run {
  fs::path dir = fs::temp_directory_path() / ("fuzz_checkpoint." + std::to_string(::getpid()));
  env::Target target = env::line_target(4);
  gnn::PolicyNet net{gnn::ModelConfig{"cnn", 3, {1, 4, 4}, "exact"}};
  torch::optim::Adam optimizer{net->parameters(), torch::optim::AdamOptions(3e-4)};
  env::VecEnv envs{target, kEnvironments, 7};
  env::VecEnv greedy_envs{target, 1, 8};
  ppo::StartCurriculum curriculum{ppo::CurriculumSettings{}};
  at::Generator generator = at::make_generator<at::CPUGeneratorImpl>(7);
  std::vector<std::string> originals;  // the saved files, by kFiles index

  fs::path file(std::size_t which) const {
    if (which == 0) return dir / "checkpoints" / kFiles[0];
    if (which == 8) return dir / kFiles[8];
    return dir / "checkpoints" / "update-00003" / kFiles[which];
  }
};

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

Run& run() {
  static Run* made = [] {
    Run* r = new Run;
    r->envs.reset();
    r->greedy_envs.reset();
    ppo::TrainingState state{3, std::vector<std::uint8_t>(kEnvironments, 1), r->curriculum.save_state(),
                             r->greedy_envs.save_state()};
    ppo::save_checkpoint(r->dir.string(), state, *r->net, r->optimizer, r->envs, r->generator);
    ppo::write_metrics_csv((r->dir / kFiles[8]).string(), {});
    for (std::size_t i = 0; i < std::size(kFiles); ++i) r->originals.push_back(read_bytes(r->file(i)));
    return r;
  }();
  return *made;
}

void resume(Run& r) {
  const ppo::TrainingState state = ppo::load_latest_checkpoint(r.dir.string(), *r.net, r.optimizer, r.envs, r.generator);
  r.curriculum.load_state(state.curriculum);
  r.greedy_envs.load_state(state.greedy_environments);
  ppo::read_metrics_csv((r.dir / kFiles[8]).string(), state.update);
  require(int(state.episode_start.size()) == r.envs.num_envs(), "episode_start does not fit the environments");
  // The restored environments are usable: every one takes its first legal action.
  std::vector<std::int64_t> actions;
  for (int e = 0; e < r.envs.num_envs(); ++e) {
    std::int64_t legal = 0;
    while (legal < r.envs.num_actions(e) && !r.envs.mask(e)[legal]) ++legal;
    if (legal == r.envs.num_actions(e)) return;  // a state without a legal move: step() would refuse it
    actions.push_back(legal);
  }
  r.envs.step(actions);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  torch::set_num_threads(1);
  run();
  std::atexit([] { std::error_code ignored; fs::remove_all(run().dir, ignored); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Run& r = run();
  const std::size_t which = std::uint8_t(data[0] - '0') % std::size(kFiles);  // '0'..'8' as listed above
  write_bytes(r.file(which), fuzz::as_text(data + 1, size - 1));
  fuzz::documented_errors_only<std::runtime_error, std::invalid_argument>([&] { resume(r); });
  write_bytes(r.file(which), r.originals[which]);
  return 0;
}
