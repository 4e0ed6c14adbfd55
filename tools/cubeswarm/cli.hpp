#pragma once
// Shared command-line plumbing: subcommand registry, option parsing, the JSON-lines driver of the
// batch-query contract, and atomic file output.
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graph/ensemble.hpp"
#include "graph/file_io.hpp"

namespace cubeswarm::cli {

/// Bad command-line usage; main prints it with the subcommand's name and exits with status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// A query line or input file that cannot be used; the message says what is wrong and where.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;
  std::string summary;
  std::function<int(int argc, char** argv)> run;  // argv[0] is the subcommand name
};
/// Registers a subcommand; call from a static initialiser in its cmd_*.cpp file.
bool register_command(Command command);
const std::map<std::string, Command>& commands();

struct Option {
  std::string name;     // without the leading "--"
  std::string metavar;  // empty for a flag
  std::string help;
  std::string default_value = {};  // shown in --help; empty = none
};

/// `--name value` / `--name=value` / `--flag` parsing with generated --help.
class ArgParser {
 public:
  ArgParser(std::string command, std::string description, std::vector<Option> options);
  /// Throws UsageError on unknown options or missing values. Returns false (after printing help to
  /// stdout) when --help was given.
  bool parse(int argc, char** argv);
  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;  // the value, else the default, else UsageError
  std::optional<std::string> get_optional(const std::string& name) const;
  long long get_int(const std::string& name) const;
  double get_double(const std::string& name) const;
  std::vector<std::string> get_list(const std::string& name) const;  // "a,b,c"; an empty item is a UsageError
  std::vector<long long> get_int_list(const std::string& name) const;  // "1,64,512,32"
  bool get_on_off(const std::string& name) const;  // "on" or "off", else UsageError
  std::string help() const;

 private:
  const Option* find(const std::string& name) const;
  std::string command_, description_;
  std::vector<Option> options_;
  std::map<std::string, std::string> values_;
};

/// Parses `{"cells": [[x, y], ...]}` (dimension 3: `[[x, y, z], ...]`) into cells; throws InputError
/// naming the offending element.
std::vector<graph::Cell> cells_from_json(const nlohmann::json& query, int dimension = 2);
/// Validated, connected ensemble from a query object (InputError on any problem).
graph::Ensemble ensemble_from_json(const nlohmann::json& query, int dimension = 2);
/// [x, y], or [x, y, z] in dimension 3.
nlohmann::json cell_json(graph::Cell c, int dimension);

/// The batch-query contract: reads JSON lines from `in`; for each, writes `answer(query)` or
/// `{"error": "line L: ..."}` (any byte sequence: not JSON, not UTF-8, nested too deep, values of the wrong
/// type or range, or an exception from `answer`) as one line to `out`, flushed, in order. Returns 0 when
/// every line was answered, 2 when any was rejected.
int answer_json_lines(std::istream& in, std::ostream& out,
                      const std::function<nlohmann::json(const nlohmann::json& query)>& answer);

using cubeswarm::write_file_atomically;  // graph/file_io.hpp
std::string read_file(const std::string& path);  // throws InputError naming the path

}  // namespace cubeswarm::cli
