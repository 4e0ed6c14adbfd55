// Target shapes from outside: ASCII-art and JSON target files (env::parse_ascii_target,
// env::parse_json_target) and the --target specs (env::resolve_targets: names, line:N, line:A-B,
// rect:WxH, SHAPE*k). The first byte picks the parser ('0' ASCII, '1' JSON, '2' spec, by value mod 3),
// the rest is its text. Contract: std::invalid_argument. Checked for every accepted target: non-empty,
// connected, distinct cells, translated to min x = min y = 0, a positive step budget; ASCII reads
// back from to_ascii unchanged; JSON keeps the listed cells up to one translation.
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "env/target.hpp"
#include "fuzz/fuzz_support.hpp"
#include "graph/ensemble.hpp"

namespace {
using namespace cubeswarm;
using fuzz::require;

void check_target(const env::Target& t) {
  require(!t.cells.empty(), "accepted an empty target");
  require(graph::validate_cells(t.cells, true).empty(), "accepted target is invalid: " + graph::validate_cells(t.cells, true));
  const graph::Bounds b = graph::bounds_of(t.cells);
  require(b.min_x == 0 && b.min_y == 0, "target not translated to the origin");
  require(t.max_steps > 0 && t.train_steps > 0, "target without a step budget");
}

void check_ascii(const std::string& text) {
  const env::Target t = env::parse_ascii_target(text, "fuzz", "input");
  check_target(t);
  const env::Target again = env::parse_ascii_target(env::to_ascii(t.cells), "fuzz", "to_ascii");
  require(again.cells == t.cells, "to_ascii does not read back as the same target");
}

void check_json(const std::string& text) {
  const env::Target t = env::parse_json_target(text, "fuzz", "input");
  check_target(t);
  const nlohmann::json listed = nlohmann::json::parse(text)["cells"];
  require(listed.size() == t.cells.size(), "JSON target lost or added cells");
  // Differences to the first cell are translation-free; as doubles they are exact for any accepted value.
  for (std::size_t i = 0; i < t.cells.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const double want = listed[i][k].get<double>() - listed[0][k].get<double>();
      const int got = k == 0 ? t.cells[i].x - t.cells[0].x : t.cells[i].y - t.cells[0].y;
      require(want == got, "cells[" + std::to_string(i) + "] read as another cell than " + listed[i].dump());
    }
}

void check_spec(const std::string& spec) {
  // Files are fuzz_target_file's ASCII and JSON modes; a spec naming a path could read any file (or
  // /dev/zero forever), so the specs stay in an empty working directory.
  if (spec.find('/') != std::string::npos) return;
  for (const env::Target& t : env::resolve_targets(spec)) {
    check_target(t);
    require(t.size() <= env::kMaxGeneratedCubes, "target beyond kMaxGeneratedCubes");
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::filesystem::path empty = std::filesystem::temp_directory_path() / ("fuzz_target_file." + std::to_string(::getpid()));
  std::filesystem::create_directories(empty);
  std::filesystem::current_path(empty);
  std::atexit([] { std::error_code ignored; std::filesystem::remove_all(std::filesystem::current_path(), ignored); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text = fuzz::as_text(data + 1, size - 1);
  fuzz::documented_errors_only<std::invalid_argument>([&] {
    switch (data[0] % 3) {
      case 0: return check_ascii(text);
      case 1: return check_json(text);
      default: return check_spec(text);
    }
  });
  return 0;
}
