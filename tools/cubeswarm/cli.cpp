#include "cubeswarm/cli.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>


namespace cubeswarm::cli {

std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> table;
  return table;
}
bool register_command(Command command) {
  const std::string name = command.name;
  registry()[name] = std::move(command);
  return true;
}
const std::map<std::string, Command>& commands() { return registry(); }

ArgParser::ArgParser(std::string command, std::string description, std::vector<Option> options)
    : command_(std::move(command)), description_(std::move(description)), options_(std::move(options)) {}

const Option* ArgParser::find(const std::string& name) const {
  for (const Option& o : options_)
    if (o.name == name) return &o;
  return nullptr;
}

bool ArgParser::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + arg + "' (see --help)");
    std::string name = arg.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Option* option = find(name);
    if (!option) throw UsageError("unknown option --" + name + " (see --help)");
    if (option->metavar.empty()) {
      if (inline_value) throw UsageError("option --" + name + " takes no value");
      value = "1";
    } else if (!inline_value) {
      if (i + 1 >= argc) throw UsageError("option --" + name + " needs a value " + option->metavar);
      value = argv[++i];
    }
    values_[name] = value;
  }
  return true;
}

bool ArgParser::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> ArgParser::get_optional(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  const Option* option = find(name);
  if (option && !option->default_value.empty()) return option->default_value;
  return std::nullopt;
}

std::string ArgParser::get(const std::string& name) const {
  if (auto v = get_optional(name)) return *v;
  throw UsageError("option --" + name + " is required (see --help)");
}

long long ArgParser::get_int(const std::string& name) const {
  const std::string v = get(name);
  std::size_t used = 0;
  long long x = 0;
  try {
    x = std::stoll(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty()) throw UsageError("option --" + name + " needs an integer, got '" + v + "'");
  return x;
}

double ArgParser::get_double(const std::string& name) const {
  const std::string v = get(name);
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty()) throw UsageError("option --" + name + " needs a number, got '" + v + "'");
  return x;
}

bool ArgParser::get_on_off(const std::string& name) const {
  const std::string v = get(name);
  if (v != "on" && v != "off") throw UsageError("--" + name + " must be on or off, got '" + v + "'");
  return v == "on";
}

std::vector<std::string> ArgParser::get_list(const std::string& name) const {
  const std::string v = get(name);
  std::vector<std::string> out;
  for (std::size_t begin = 0; begin <= v.size();) {
    const std::size_t end = std::min(v.find(',', begin), v.size());
    if (end == begin) throw UsageError("option --" + name + " has an empty item in '" + v + "'");
    out.push_back(v.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

std::vector<long long> ArgParser::get_int_list(const std::string& name) const {
  std::vector<long long> out;
  for (const std::string& item : get_list(name)) {
    std::size_t used = 0;
    long long x = 0;
    try {
      x = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) throw UsageError("option --" + name + " needs comma-separated integers, got '" + get(name) + "'");
    out.push_back(x);
  }
  return out;
}

std::string ArgParser::help() const {
  std::ostringstream os;
  os << "usage: cubeswarm " << command_ << " [options]\n\n" << description_ << "\n\noptions:\n";
  for (const Option& o : options_) {
    std::string left = "  --" + o.name + (o.metavar.empty() ? "" : " " + o.metavar);
    os << left << std::string(left.size() < 28 ? 28 - left.size() : 1, ' ') << o.help;
    if (!o.default_value.empty()) os << " (default: " << o.default_value << ")";
    os << "\n";
  }
  os << "  --help                    show this message\n";
  return os.str();
}

std::vector<graph::Cell> cells_from_json(const nlohmann::json& query, int dimension) {
  const std::string form = dimension == 3 ? "[x, y, z]" : "[x, y]";
  if (!query.is_object()) throw InputError("expected a JSON object {\"cells\": [" + form + ", ...]}");
  const auto it = query.find("cells");
  if (it == query.end()) throw InputError("missing key \"cells\"");
  if (!it->is_array()) throw InputError("\"cells\" must be an array of " + form + (dimension == 3 ? " triples" : " pairs"));
  std::vector<graph::Cell> cells;
  cells.reserve(it->size());
  for (std::size_t i = 0; i < it->size(); ++i) {
    const auto& cell = (*it)[i];
    const std::string where = "cells[" + std::to_string(i) + "]";
    if (!cell.is_array() || cell.size() != std::size_t(dimension))
      throw InputError(where + " must be " + (dimension == 3 ? "a triple " : "a pair ") + form + ", got " + cell.dump());
    int xyz[3] = {0, 0, 0};
    for (int k = 0; k < dimension; ++k) {
      const auto& v = cell[k];
      if (!v.is_number_integer())
        throw InputError(where + "[" + std::to_string(k) + "] must be an integer, got " + v.dump());
      const long long value = v.is_number_unsigned() ? (long long)std::min<unsigned long long>(v.get<unsigned long long>(), 1ULL << 62)
                                                     : v.get<long long>();
      if (value > graph::kMaxCoordinate || value < -graph::kMaxCoordinate)
        throw InputError(where + "[" + std::to_string(k) + "] = " + v.dump() + " is out of range (|coordinate| <= " +
                         std::to_string(graph::kMaxCoordinate) + ")");
      xyz[k] = int(value);
    }
    cells.push_back({xyz[0], xyz[1], xyz[2]});
  }
  return cells;
}

graph::Ensemble ensemble_from_json(const nlohmann::json& query, int dimension) {
  std::vector<graph::Cell> cells = cells_from_json(query, dimension);
  if (std::string err = graph::validate_cells(cells, true); !err.empty()) throw InputError(err);
  try {
    return graph::Ensemble(cells);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

nlohmann::json cell_json(graph::Cell c, int dimension) {
  return dimension == 3 ? nlohmann::json::array({c.x, c.y, c.z}) : nlohmann::json::array({c.x, c.y});
}

namespace {

// nlohmann's parser recurses once per nesting level: a line of a million '[' would overflow the stack.
// Queries are two levels deep; anything deeper than this is refused before parsing.
constexpr int kMaxNesting = 64;

bool nested_deeper_than(const std::string& line, int limit) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : line) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

}  // namespace

int answer_json_lines(std::istream& in, std::ostream& out,
                      const std::function<nlohmann::json(const nlohmann::json& query)>& answer) {
  int status = 0;
  std::string line;
  for (long long number = 1; std::getline(in, line); ++number) {
    nlohmann::json reply;
    const std::string where = "line " + std::to_string(number) + ": ";
    try {
      if (nested_deeper_than(line, kMaxNesting))
        throw InputError("nested deeper than " + std::to_string(kMaxNesting) + " levels");
      const nlohmann::json query = nlohmann::json::parse(line);
      reply = answer(query);
    } catch (const nlohmann::json::parse_error& e) {
      reply = {{"error", where + "not valid JSON (" + std::string(e.what()) + ")"}};
    } catch (const std::exception& e) {  // InputError, invalid_argument, a JSON value of the wrong type or range
      reply = {{"error", where + e.what()}};
    }
    if (reply.contains("error")) status = 2;
    // An error message may quote the line's bytes, which need not be UTF-8: replaced, never a throw.
    out << reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n' << std::flush;
  }
  return status;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot read file '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace cubeswarm::cli
