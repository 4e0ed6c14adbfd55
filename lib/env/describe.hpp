#pragma once
// Text form of a configuration for error messages: the JSON of the CLI, {"cells": [[x, y], ...]}.
#include <string>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::env {

inline std::string describe_cells(const std::vector<graph::Cell>& cells) {
  std::string s = "{\"cells\": [";
  for (std::size_t i = 0; i < cells.size(); ++i)
    s += (i ? ", [" : "[") + std::to_string(cells[i].x) + ", " + std::to_string(cells[i].y) + "]";
  return s + "]}";
}

}  // namespace cubeswarm::env
