// JSON-lines queries: the batch contract of every query subcommand (cli::answer_json_lines) and the
// query → cells parsing behind it (cli::cells_from_json, cli::ensemble_from_json). The input is a whole
// batch. Checked: one reply per input line, each a JSON object holding either the answer or an error
// naming its line; exit status 2 exactly when a line was refused; accepted cells are exactly the
// query's integers (nothing wrapped or truncated), in range, and make a valid connected ensemble.
#include <sstream>
#include <string>
#include <vector>

#include "cubeswarm/cli.hpp"
#include "env/moves.hpp"
#include "fuzz/fuzz_support.hpp"
#include "graph/ensemble.hpp"

namespace {
using namespace cubeswarm;
using fuzz::require;

nlohmann::json answer(const nlohmann::json& query) {
  const std::vector<graph::Cell> cells = cli::cells_from_json(query);
  const nlohmann::json& listed = query.at("cells");
  require(listed.size() == cells.size(), "cells_from_json lost or added cells");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const graph::Cell c = cells[i];
    require(listed[i][0] == c.x && listed[i][1] == c.y,
            "cell " + std::to_string(i) + " read as (" + std::to_string(c.x) + ", " + std::to_string(c.y) +
                ") from " + listed[i].dump());
    require(std::abs(c.x) <= graph::kMaxCoordinate && std::abs(c.y) <= graph::kMaxCoordinate, "cell out of range");
  }
  const graph::Ensemble ensemble = cli::ensemble_from_json(query);
  require(ensemble.size() == int(cells.size()), "ensemble size differs from the cells");
  require(graph::validate_cells(cells, true).empty(), "an accepted ensemble fails validate_cells");
  const std::size_t moves = env::legal_moves(ensemble, env::Connectivity::global()).size();
  return {{"cubes", ensemble.size()}, {"moves", moves}};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string batch = fuzz::as_text(data, size);
  std::istringstream in(batch);
  std::ostringstream out;
  const int status = cli::answer_json_lines(in, out, answer);

  std::size_t lines = 0;  // as std::getline counts them: a last line without '\n' counts too
  for (std::size_t i = 0; i < batch.size(); ++i)
    if (batch[i] == '\n' || i + 1 == batch.size()) ++lines;
  std::istringstream replies(out.str());
  std::size_t answered = 0, refused = 0;
  for (std::string line; std::getline(replies, line);) {
    const nlohmann::json reply = nlohmann::json::parse(line, nullptr, false);
    require(!reply.is_discarded() && reply.is_object(), "reply is not a JSON object: " + line);
    const std::string number = "line " + std::to_string(answered + refused + 1) + ": ";
    if (reply.contains("error")) {
      require(reply["error"].is_string() && reply["error"].get<std::string>().rfind(number, 0) == 0,
              "error does not name its line (" + number + "): " + line);
      ++refused;
    } else {
      require(reply.contains("cubes"), "reply is neither an answer nor an error: " + line);
      ++answered;
    }
  }
  require(answered + refused == lines,
          std::to_string(answered + refused) + " replies to " + std::to_string(lines) + " lines");
  require(status == (refused > 0 ? 2 : 0), "status " + std::to_string(status) + " with " + std::to_string(refused) +
                                                " refused lines");
  return 0;
}
