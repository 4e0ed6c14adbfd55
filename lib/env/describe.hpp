#pragma once
// Text form of a configuration for error messages: the JSON of the CLI, {"cells": [[x, y], ...]}
// ([x, y, z] when a cell lies off the plane z = 0).
#include <algorithm>
#include <string>
#include <vector>

#include "graph/cell.hpp"

namespace cubeswarm::env {

inline std::string describe_cells(const std::vector<graph::Cell>& cells) {
  const bool three_d = std::any_of(cells.begin(), cells.end(), [](graph::Cell c) { return c.z != 0; });
  std::string s = "{\"cells\": [";
  for (std::size_t i = 0; i < cells.size(); ++i)
    s += (i ? ", [" : "[") + std::to_string(cells[i].x) + ", " + std::to_string(cells[i].y) +
         (three_d ? ", " + std::to_string(cells[i].z) : "") + "]";
  return s + "]}";
}

}  // namespace cubeswarm::env
