// cube_controller: the program one cube runs, as a stand-alone binary without LibTorch (issue 12's
// footprint). It loads the compact weights (`cubeswarm export-dense --format controller`) and answers
// JSON lines on stdin: {"cells": [[dx, dy], ...]} — what the cube knows around it, itself at [0, 0]
// (added if missing) — with {"logits": [ccw, cw], "legal": [ccw, cw], "vote": action or -1,
// "multiply_adds": n, "messages": m, "weight_bytes", "buffer_bytes"} computed by the same controllers exchanging the same messages
// as in the swarm simulator, or {"error": ...} for a bad line (the JSON-lines contract of every
// cubeswarm batch command: the batch goes on, exit 2 at the end). One decision has no episode: for a
// model with memory no cube has moved, and for one that reads runs the cells given are the whole swarm
// (its N, and the lines counted among them).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cubeswarm/cli.hpp"
#include "graph/ensemble.hpp"
#include "swarm/controller_weights.hpp"
#include "swarm/sync_swarm.hpp"

int main(int argc, char** argv) {
  using namespace cubeswarm;
  if (argc != 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: cube_controller WEIGHTS.bin < views.jsonl\n"
                 "  Each input line {\"cells\": [[dx, dy], ...]}: the cubes around this one (itself at [0, 0]).\n"
                 "  Each output line {\"logits\", \"legal\", \"vote\", \"multiply_adds\", \"messages\"} or {\"error\"}.\n";
    return argc == 2 ? 0 : 2;
  }
  swarm::ControllerWeights weights;
  try {
    weights = swarm::load_controller_weights(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  swarm::SyncSwarm swarm(weights, {});
  return cli::answer_json_lines(std::cin, std::cout, [&](const nlohmann::json& query) {
    std::vector<graph::Cell> cells{{0, 0}};
    for (const graph::Cell& cell : cli::cells_from_json(query))
      if (cell != graph::Cell{0, 0}) cells.push_back(cell);
    if (const std::string problem = graph::validate_cells(cells); !problem.empty()) throw cli::InputError(problem);
    const swarm::Decision d = swarm.decide(graph::Ensemble(cells));
    const swarm::CubeController& me = swarm.cubes()[0];
    return nlohmann::json{{"logits", me.logits()}, {"legal", me.legal()}, {"vote", me.vote().action},
                          {"multiply_adds", me.multiply_adds()}, {"messages", d.traffic.messages},
                          {"weight_bytes", weights.parameter_floats() * sizeof(float)}, {"buffer_bytes", me.buffer_bytes()}};
  });
}
