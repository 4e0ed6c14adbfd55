// Model directories (info/policy/eval --model): gnn::model_info and gnn::PolicyEvaluator, i.e.
// gnn::load_model reading model.json and model.pt. The first byte picks the file the rest replaces in a
// real model directory ('0' model.json, '1' model.pt, by value mod 2); the other file stays the real
// one (a small cnn made with gnn::create_model at start-up). Contract: std::invalid_argument naming the
// file. Checked for every accepted directory: the metadata describes the architecture model.json names
// and that loads, and the policy answers a query with one logit pair per cube.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <torch/torch.h>

#include "fuzz/fuzz_support.hpp"
#include "gnn/model_files.hpp"

namespace {
using namespace cubeswarm;
namespace fs = std::filesystem;
using fuzz::require;

struct ModelDir {
  fs::path dir;
  std::string json, archive;  // the real files
};

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

const ModelDir& model_dir() {
  static const ModelDir made = [] {
    ModelDir m;
    m.dir = fs::temp_directory_path() / ("fuzz_model_dir." + std::to_string(::getpid()));
    gnn::create_model(gnn::ModelConfig{"cnn", 3, {1, 4, 4}, "exact"}, 1, m.dir.string());
    m.json = read_bytes(m.dir / "model.json");
    m.archive = read_bytes(m.dir / "model.pt");
    return m;
  }();
  return made;
}

void check(const ModelDir& m) {
  const nlohmann::json info = gnn::model_info(m.dir.string());
  const gnn::ModelConfig config = gnn::ModelConfig::from_json(info);
  // The architecture is the one model.json names (no number read as another).
  const nlohmann::json given = nlohmann::json::parse(read_bytes(m.dir / "model.json"));
  for (const char* key : {"family", "kernel", "channels"})
    require(info.at(key) == given.at(key), std::string(key) + " " + given.at(key).dump() + " loaded as " + info.at(key).dump());
  require(info["parameters"].is_number_integer() && info["parameters"].get<long long>() > 0, "no parameters: " + info.dump());
  require(info["radius"] == config.receptive_radius(), "radius does not fit the architecture: " + info.dump());
  const gnn::PolicyEvaluator policy(m.dir.string());
  const nlohmann::json reply = policy.evaluate(graph::Ensemble({{0, 0}, {1, 0}, {1, 1}}));
  require(reply["logits"].size() == 3 && reply["logits"][0].size() == 2, "policy reply of the wrong shape: " + reply.dump());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  torch::set_num_threads(1);
  model_dir();
  std::atexit([] { std::error_code ignored; fs::remove_all(model_dir().dir, ignored); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const ModelDir& m = model_dir();
  const std::string bytes = fuzz::as_text(data + 1, size - 1);
  const bool archive = data[0] % 2 == 1;
  write_bytes(m.dir / "model.json", archive ? m.json : bytes);
  write_bytes(m.dir / "model.pt", archive ? bytes : m.archive);
  fuzz::documented_errors_only<std::invalid_argument>([&] { check(m); });
  return 0;
}
