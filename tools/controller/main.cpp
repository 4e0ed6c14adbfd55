// cube_controller: the program one cube runs, as a stand-alone binary without LibTorch (issue 12's
// footprint). It loads the compact weights (`cubeswarm export-dense --format controller`) and answers
// JSON lines on stdin: {"cells": [[dx, dy], ...]} — what the cube knows around it, itself at [0, 0]
// (added if missing) — with {"logits": [ccw, cw], "legal": [ccw, cw], "vote": action or -1,
// "multiply_adds": n, "messages": m, "weight_bytes", "buffer_bytes"} computed by the same controllers exchanging the same messages
// as in the swarm simulator, or {"error": ...} for a bad line (the batch goes on, exit 2 at the end).
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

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
  bool bad = false;
  for (std::string line; std::getline(std::cin, line);) {
    nlohmann::json out;
    try {
      const nlohmann::json in = nlohmann::json::parse(line);
      std::vector<graph::Cell> cells{{0, 0}};
      for (const nlohmann::json& c : in.at("cells")) {
        const graph::Cell cell{c.at(0).get<int>(), c.at(1).get<int>()};
        if (cell != graph::Cell{0, 0}) cells.push_back(cell);
      }
      if (const std::string problem = graph::validate_cells(cells); !problem.empty()) throw std::invalid_argument(problem);
      const swarm::Decision d = swarm.decide(graph::Ensemble(cells));
      const swarm::CubeController& me = swarm.cubes()[0];
      out = {{"logits", me.logits()}, {"legal", me.legal()}, {"vote", me.vote().action},
             {"multiply_adds", me.multiply_adds()}, {"messages", d.traffic.messages},
             {"weight_bytes", weights.parameter_floats() * sizeof(float)}, {"buffer_bytes", me.buffer_bytes()}};
    } catch (const std::exception& e) {
      out = {{"error", e.what()}};
      bad = true;
    }
    std::cout << out.dump() << "\n" << std::flush;
  }
  return bad ? 2 : 0;
}
