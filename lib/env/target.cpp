#include "env/target.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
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

// A JSON integer within ±kMaxCoordinate, else nullopt. Read unsigned values as unsigned: above
// 2^63 - 1, get<long long>() wraps them to negatives (and std::abs of the minimum overflows).
std::optional<int> coordinate(const nlohmann::json& v) {
  if (v.is_number_unsigned())
    return v.get<unsigned long long>() <= graph::kMaxCoordinate ? std::optional<int>(int(v.get<unsigned long long>()))
                                                                 : std::nullopt;
  const long long value = v.get<long long>();
  if (value > graph::kMaxCoordinate || value < -graph::kMaxCoordinate) return std::nullopt;
  return int(value);
}

Target with_default_budget(std::string name, std::vector<graph::Cell> cells) {
  Target t;
  t.name = std::move(name);
  t.cells = normalised(std::move(cells));
  t.max_steps = default_max_steps(t.cells);
  t.train_steps = kDefaultTrainSteps;
  return t;
}

}  // namespace

std::vector<graph::Cell> normalised(std::vector<graph::Cell> cells) {
  const graph::Bounds b = graph::bounds_of(cells);
  for (graph::Cell& c : cells) c = {c.x - b.min_x, c.y - b.min_y, c.z - b.min_z};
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

int default_max_steps(const std::vector<graph::Cell>& cells) {
  const graph::Bounds b = graph::bounds_of(cells);
  const long long n = (long long)cells.size(), side = std::max({b.width(), b.height(), b.depth()});
  return int(std::min<long long>(std::max(100 * n, 4 * n * side), std::numeric_limits<int>::max()));
}

Target line_target(int n) {
  if (n < 3 || n > kMaxGeneratedCubes)
    throw std::invalid_argument("line:N needs 3 <= N <= " + std::to_string(kMaxGeneratedCubes) + ", got " +
                                std::to_string(n));
  std::vector<graph::Cell> cells;
  for (int x = 0; x < n; ++x) cells.push_back({x, 0});
  return with_default_budget("line:" + std::to_string(n), std::move(cells));
}

Target rect_target(int w, int h) {
  const std::string name = "rect:" + std::to_string(w) + "x" + std::to_string(h);
  if (w < 1 || h < 1 || (long long)w * h < 3 || (long long)w * h > kMaxGeneratedCubes)
    throw std::invalid_argument(name + ": needs W, H >= 1 and 3 <= W·H <= " + std::to_string(kMaxGeneratedCubes));
  std::vector<graph::Cell> cells;  // reading order, as an ASCII file of the block would give
  for (int y = h - 1; y >= 0; --y)
    for (int x = 0; x < w; ++x) cells.push_back({x, y});
  return with_default_budget(name, std::move(cells));
}

Target box_target(int w, int h, int d) {
  const std::string name = "box:" + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(d);
  if (w < 1 || h < 1 || d < 1 || (long long)w * h * d < 3 || (long long)w * h * d > kMaxGeneratedCubes)
    throw std::invalid_argument(name + ": needs W, H, D >= 1 and 3 <= W·H·D <= " + std::to_string(kMaxGeneratedCubes));
  std::vector<graph::Cell> cells;  // layer by layer from the top, each in reading order
  for (int z = d - 1; z >= 0; --z)
    for (int y = h - 1; y >= 0; --y)
      for (int x = 0; x < w; ++x) cells.push_back({x, y, z});
  Target box = with_default_budget(name, std::move(cells));
  box.swarm = &pivot3d();
  return box;
}

Target scaled_target(const Target& shape, int k) {
  const std::string name = shape.name + "*" + std::to_string(k);
  const int layers = shape.swarm->lattice().dimension() == 3 ? k : 1;
  if (k < 1 || (long long)shape.size() * k * k * layers > kMaxGeneratedCubes)
    throw std::invalid_argument(name + ": needs k >= 1 and at most " + std::to_string(kMaxGeneratedCubes) + " cubes");
  std::vector<graph::Cell> cells;
  for (graph::Cell c : shape.cells)
    for (int dz = layers - 1; dz >= 0; --dz)
      for (int dy = k - 1; dy >= 0; --dy)
        for (int dx = 0; dx < k; ++dx) cells.push_back({c.x * k + dx, c.y * k + dy, c.z * layers + dz});
  Target scaled = with_default_budget(name, std::move(cells));
  scaled.swarm = shape.swarm;
  return scaled;
}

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

Target parse_json_target(const std::string& text, const std::string& name, const std::string& source,
                         const SwarmModel& swarm) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number beyond double
    throw std::invalid_argument(source + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  const bool three_d = swarm.lattice().dimension() == 3;
  const std::string form = three_d ? "[x, y, z]" : "[x, y]";
  if (!doc.is_object() || !doc.contains("cells") || !doc["cells"].is_array())
    throw std::invalid_argument(source + ": expected {\"cells\": [" + form + ", ...]}");
  std::vector<graph::Cell> cells;
  const auto& list = doc["cells"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& cell = list[i];
    const std::string here = source + ": cells[" + std::to_string(i) + "]";
    const bool integers = cell.is_array() && std::all_of(cell.begin(), cell.end(), [](const nlohmann::json& v) {
                            return v.is_number_integer();
                          });
    if (!integers || cell.size() != (three_d ? 3 : 2))
      throw std::invalid_argument(here + " must be " + (three_d ? "three integers " : "a pair of integers ") + form +
                                  " for swarm " + swarm.name() + ", got " + cell.dump());
    const std::optional<int> x = coordinate(cell[0]), y = coordinate(cell[1]);
    const std::optional<int> z = three_d ? coordinate(cell[2]) : std::optional<int>(0);
    if (!x || !y || !z)
      throw std::invalid_argument(here + " = " + cell.dump() + " is out of range (|coordinate| <= " +
                                  std::to_string(graph::kMaxCoordinate) + ")");
    cells.push_back({*x, *y, *z});
  }
  if (std::string err = graph::validate_cells(cells, true); !err.empty())
    throw std::invalid_argument(source + ": " + err);
  if (doc.contains("swarm")) {
    const nlohmann::json& recorded = doc["swarm"];
    if (!recorded.is_string()) throw std::invalid_argument(source + ": \"swarm\" must be a string, got " + recorded.dump());
    if (recorded.get<std::string>() != swarm.name())
      throw std::invalid_argument(source + ": the target is for swarm '" + recorded.get<std::string>() + "', not '" +
                                  swarm.name() + "' (pass --swarm " + recorded.get<std::string>() + ")");
  }
  Target t = with_default_budget(name, std::move(cells));
  t.swarm = &swarm;
  return t;
}

namespace {

// The decimal number `text` in [0, limit], else nullopt (no sign, no spaces, no overflow).
std::optional<int> whole_number(const std::string& text, int limit = kMaxGeneratedCubes) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  const long long value = std::stoll(text);
  if (value > limit) return std::nullopt;
  return int(value);
}


// resolve_target without setting the swarm (a JSON file's "swarm" is checked against it).
Target resolve_shape(const std::string& name_or_file, const SwarmModel& swarm) {
  if (builtins().count(name_or_file)) return builtin_target(name_or_file);
  std::ifstream file(name_or_file, std::ios::binary);
  if (const std::size_t star = name_or_file.find_last_of('*'); !file && star != std::string::npos) {
    const std::optional<int> k = whole_number(name_or_file.substr(star + 1));
    if (!k || star == 0)
      throw std::invalid_argument("'" + name_or_file + "': expected SHAPE*k, e.g. table*2, with k a whole number");
    return scaled_target(resolve_shape(name_or_file.substr(0, star), swarm), *k);
  }
  if (!file && name_or_file.rfind("line:", 0) == 0) {
    const std::string size = name_or_file.substr(5);
    if (size.find('-') != std::string::npos)
      throw std::invalid_argument("'" + name_or_file + "' is a range of sizes; only `train --target` takes one");
    const std::optional<int> n = whole_number(size);
    if (!n) throw std::invalid_argument("'" + name_or_file + "': expected line:N with N a whole number");
    return line_target(*n);
  }
  if (!file && name_or_file.rfind("rect:", 0) == 0) {
    const std::string sides = name_or_file.substr(5);
    const std::size_t x = sides.find('x');
    const std::optional<int> w = x == std::string::npos ? std::nullopt : whole_number(sides.substr(0, x));
    const std::optional<int> h = x == std::string::npos ? std::nullopt : whole_number(sides.substr(x + 1));
    if (!w || !h) throw std::invalid_argument("'" + name_or_file + "': expected rect:WxH, e.g. rect:5x4");
    return rect_target(*w, *h);
  }
  if (!file && name_or_file.rfind("box:", 0) == 0) {
    const std::string sides = name_or_file.substr(4);
    const std::size_t x1 = sides.find('x'), x2 = x1 == std::string::npos ? x1 : sides.find('x', x1 + 1);
    const std::optional<int> w = x2 == std::string::npos ? std::nullopt : whole_number(sides.substr(0, x1));
    const std::optional<int> h = x2 == std::string::npos ? std::nullopt : whole_number(sides.substr(x1 + 1, x2 - x1 - 1));
    const std::optional<int> d = x2 == std::string::npos ? std::nullopt : whole_number(sides.substr(x2 + 1));
    if (!w || !h || !d) throw std::invalid_argument("'" + name_or_file + "': expected box:WxHxD, e.g. box:2x2x2");
    if (swarm.lattice().dimension() != 3)
      throw std::invalid_argument("'" + name_or_file + "' is a 3D target; swarm " + swarm.name() +
                                  " lives on the square lattice (use --swarm pivot3d, or rect:WxH)");
    return box_target(*w, *h, *d);
  }
  if (!file) {
    std::string names;
    for (const std::string& n : builtin_target_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown target '" + name_or_file + "': neither a built-in (" + names +
                                "), line:N, rect:WxH, box:WxHxD, SHAPE*k nor a readable file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  const std::size_t slash = name_or_file.find_last_of('/');
  std::string stem = name_or_file.substr(slash == std::string::npos ? 0 : slash + 1);
  const std::size_t dot = stem.find_last_of('.');
  const std::string extension = dot == std::string::npos ? "" : stem.substr(dot);
  if (dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
  if (extension == ".json") return parse_json_target(text.str(), stem, name_or_file, swarm);
  return parse_ascii_target(text.str(), stem, name_or_file);
}

}  // namespace

Target resolve_target(const std::string& name_or_file, const SwarmModel& swarm) {
  Target t = resolve_shape(name_or_file, swarm);
  t.swarm = &swarm;
  return t;
}

std::vector<Target> resolve_targets(const std::string& spec, const SwarmModel& swarm) {
  const std::size_t dash = spec.find('-');
  if (spec.rfind("line:", 0) != 0 || dash == std::string::npos) return {resolve_target(spec, swarm)};
  const std::optional<int> low = whole_number(spec.substr(5, dash - 5)), high = whole_number(spec.substr(dash + 1));
  if (!low || !high || *low > *high || *high - *low >= 1000)
    throw std::invalid_argument("'" + spec + "': expected line:A-B with whole numbers A <= B, at most 1000 sizes");
  std::vector<Target> targets;
  for (int n = *low; n <= *high; ++n) {
    targets.push_back(line_target(n));
    targets.back().swarm = &swarm;
  }
  return targets;
}

const Target& largest_target(const std::vector<Target>& targets) {
  return *std::max_element(targets.begin(), targets.end(),
                           [](const Target& a, const Target& b) { return a.size() < b.size(); });
}

std::string to_ascii(const std::vector<graph::Cell>& cells) {
  const graph::Bounds b = graph::bounds_of(cells);
  std::string out;
  for (int z = b.max_z; z >= b.min_z; --z) {
    std::vector<std::string> rows(b.height(), std::string(b.width(), '.'));
    for (graph::Cell c : cells)
      if (c.z == z) rows[b.max_y - c.y][c.x - b.min_x] = '#';
    if (b.depth() > 1) out += "z = " + std::to_string(z) + "\n";
    for (const std::string& r : rows) out += r + "\n";
  }
  return out;
}

}  // namespace cubeswarm::env
