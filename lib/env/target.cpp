#include "env/target.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "graph/connectivity.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

struct Builtin {
  std::string ascii;
  int max_steps;
  long long train_steps;
};

// Kept in code so the binary works from any directory; a test checks data/targets/*.txt against these.
const std::map<std::string, Builtin>& builtins() {
  static const std::map<std::string, Builtin> table = {
      {"line", {"#########\n", 300, 40000}},
      {"table", {"#####\n#...#\n#...#\n", 800, 100000}},
      {"chair", {"#..\n#..\n###\n#.#\n#.#\n", 800, 100000}},
      {"sunshield", {".###.\n#####\n.###.\n", 2000, 120000}},
  };
  return table;
}

std::string position_text(const std::string& source, int line, int column) {
  return source + ":" + std::to_string(line) + ":" + std::to_string(column);
}

// Index of the first cell not face-connected to cells[0], or -1. Cells must be distinct.
int first_disconnected(const std::vector<graph::Cell>& cells) {
  const std::vector<int> label = graph::connected_components(graph::Ensemble(cells));
  const auto it = std::find_if(label.begin(), label.end(), [](int l) { return l != 0; });
  return it == label.end() ? -1 : int(it - label.begin());
}

Target with_default_budget(std::string name, std::vector<graph::Cell> cells) {
  Target t;
  t.name = std::move(name);
  t.cells = normalised(std::move(cells));
  t.max_steps = default_max_steps(t.size());
  t.train_steps = kDefaultTrainSteps;
  return t;
}

}  // namespace

std::vector<graph::Cell> normalised(std::vector<graph::Cell> cells) {
  const graph::Bounds b = graph::bounds_of(cells);
  for (graph::Cell& c : cells) c = {c.x - b.min_x, c.y - b.min_y};
  return cells;
}

const std::vector<std::string>& builtin_target_names() {
  static const std::vector<std::string> names = {"line", "table", "chair", "sunshield"};
  return names;
}

const std::string& builtin_target_ascii(const std::string& name) {
  const auto it = builtins().find(name);
  if (it == builtins().end()) throw std::invalid_argument("unknown built-in target '" + name + "'");
  return it->second.ascii;
}

Target builtin_target(const std::string& name) {
  Target t = parse_ascii_target(builtin_target_ascii(name), name, "built-in target " + name);
  t.max_steps = builtins().at(name).max_steps;
  t.train_steps = builtins().at(name).train_steps;
  return t;
}

int default_max_steps(int n) { return 100 * n; }

Target parse_ascii_target(const std::string& text, const std::string& name, const std::string& source) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string row; std::getline(in, row);) {
    if (!row.empty() && row.back() == '\r') row.pop_back();
    rows.push_back(row);
  }
  while (!rows.empty() && rows.back().find('#') == std::string::npos &&
         rows.back().find_first_not_of(" .") == std::string::npos)
    rows.pop_back();
  std::vector<graph::Cell> cells;
  std::vector<std::pair<int, int>> where;  // (line, column), 1-based, per cell
  const int height = int(rows.size());
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < int(rows[r].size()); ++c) {
      const char ch = rows[r][c];
      if (ch == '#') {
        cells.push_back({c, height - 1 - r});
        where.emplace_back(r + 1, c + 1);
      } else if (ch != '.' && ch != ' ') {
        throw std::invalid_argument(position_text(source, r + 1, c + 1) + ": unexpected character '" +
                                    std::string(1, ch) + "' (use '#' for a cube, '.' or space for empty)");
      }
    }
  if (cells.empty()) throw std::invalid_argument(source + ": no cubes ('#') in the target");
  if (const int lost = first_disconnected(cells); lost >= 0)
    throw std::invalid_argument(position_text(source, where[lost].first, where[lost].second) +
                                ": cube not face-connected to the first cube at line " +
                                std::to_string(where[0].first) + " column " + std::to_string(where[0].second) +
                                " (a target must be one connected shape)");
  return with_default_budget(name, std::move(cells));
}

Target parse_json_target(const std::string& text, const std::string& name, const std::string& source) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(source + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!doc.is_object() || !doc.contains("cells") || !doc["cells"].is_array())
    throw std::invalid_argument(source + ": expected {\"cells\": [[x, y], ...]}");
  std::vector<graph::Cell> cells;
  const auto& list = doc["cells"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& pair = list[i];
    const std::string here = source + ": cells[" + std::to_string(i) + "]";
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_integer() || !pair[1].is_number_integer())
      throw std::invalid_argument(here + " must be a pair of integers [x, y], got " + pair.dump());
    const long long x = pair[0].get<long long>(), y = pair[1].get<long long>();
    if (std::max(std::abs(x), std::abs(y)) > graph::kMaxCoordinate)
      throw std::invalid_argument(here + " = " + pair.dump() + " is out of range (|coordinate| <= " +
                                  std::to_string(graph::kMaxCoordinate) + ")");
    cells.push_back({int(x), int(y)});
  }
  if (std::string err = graph::validate_cells(cells, true); !err.empty())
    throw std::invalid_argument(source + ": " + err);
  return with_default_budget(name, std::move(cells));
}

Target resolve_target(const std::string& name_or_file) {
  if (builtins().count(name_or_file)) return builtin_target(name_or_file);
  std::ifstream file(name_or_file, std::ios::binary);
  if (!file) {
    std::string names;
    for (const std::string& n : builtin_target_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown target '" + name_or_file + "': neither a built-in (" + names +
                                ") nor a readable file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  const std::size_t slash = name_or_file.find_last_of('/');
  std::string stem = name_or_file.substr(slash == std::string::npos ? 0 : slash + 1);
  const std::size_t dot = stem.find_last_of('.');
  const std::string extension = dot == std::string::npos ? "" : stem.substr(dot);
  if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
  if (extension == ".json") return parse_json_target(text.str(), stem, name_or_file);
  return parse_ascii_target(text.str(), stem, name_or_file);
}

std::string to_ascii(const std::vector<graph::Cell>& cells) {
  const graph::Bounds b = graph::bounds_of(cells);
  std::vector<std::string> rows(b.height(), std::string(b.width(), '.'));
  for (graph::Cell c : cells) rows[b.max_y - c.y][c.x - b.min_x] = '#';
  std::string out;
  for (const std::string& r : rows) out += r + "\n";
  return out;
}

}  // namespace cubeswarm::env
