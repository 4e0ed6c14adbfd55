#include "ppo/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "ppo/plot.hpp"
#include "graph/file_io.hpp"

namespace cubeswarm::ppo {
namespace {

// One table of columns serves writing and reading.
struct Column {
  const char* name;
  std::function<double(const UpdateLog&)> get;
  std::function<void(UpdateLog&, double)> set;
};
#define CUBESWARM_COLUMN(field) \
  Column { #field, [](const UpdateLog& r) { return double(r.field); }, [](UpdateLog& r, double v) { r.field = decltype(r.field)(v); } }
const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
      CUBESWARM_COLUMN(update),         CUBESWARM_COLUMN(steps),
      CUBESWARM_COLUMN(seconds),        CUBESWARM_COLUMN(policy_loss),
      CUBESWARM_COLUMN(value_loss),     CUBESWARM_COLUMN(entropy_loss),
      CUBESWARM_COLUMN(approx_kl),      CUBESWARM_COLUMN(clip_fraction),
      CUBESWARM_COLUMN(first_ratio_error),
      CUBESWARM_COLUMN(explained_variance), CUBESWARM_COLUMN(episodes),
      CUBESWARM_COLUMN(episode_return), CUBESWARM_COLUMN(episode_length),
      CUBESWARM_COLUMN(success_rate),   CUBESWARM_COLUMN(steps_per_second),
      CUBESWARM_COLUMN(curriculum_moves), CUBESWARM_COLUMN(env_seconds),
      CUBESWARM_COLUMN(rollout_forward_seconds), CUBESWARM_COLUMN(update_forward_seconds),
      CUBESWARM_COLUMN(backward_seconds), CUBESWARM_COLUMN(optimizer_seconds),
      CUBESWARM_COLUMN(flops),
  };
  return table;
}
#undef CUBESWARM_COLUMN

}  // namespace

void write_metrics_csv(const std::string& path, const std::vector<UpdateLog>& log) {
  std::ostringstream os;
  for (std::size_t c = 0; c < columns().size(); ++c) os << (c ? "," : "") << columns()[c].name;
  os << "\n";
  for (const UpdateLog& row : log) {
    for (std::size_t c = 0; c < columns().size(); ++c) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.10g", columns()[c].get(row));
      os << (c ? "," : "") << buf;
    }
    os << "\n";
  }
  write_file_atomically(path, os.str());
}

std::vector<UpdateLog> read_metrics_csv(const std::string& path, int up_to_update) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::string line;
  std::getline(in, line);
  std::vector<UpdateLog> log;
  for (int number = 2; std::getline(in, line); ++number) {
    std::stringstream ss(line);
    std::string cell;
    UpdateLog row;
    std::size_t c = 0;
    for (; std::getline(ss, cell, ',') && c < columns().size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0')
        throw std::runtime_error(path + ":" + std::to_string(number) + ": column " + columns()[c].name +
                                 " is not a number");
      columns()[c].set(row, v);
    }
    if (c != columns().size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " +
                               std::to_string(columns().size()) + " columns");
    if (row.update <= up_to_update) log.push_back(row);
  }
  return log;
}

void write_training_curve_svg(const std::string& path, const std::vector<UpdateLog>& log, const std::string& title) {
  Series success{"success rate of finished episodes", {}, {}, {}, {}, ""};
  Series ret{"mean episode return", {}, {}, {}, {}, ""};
  Series length{"mean episode length", {}, {}, {}, {}, ""};
  for (const UpdateLog& row : log) {
    for (Series* s : {&success, &ret, &length}) s->x.push_back(double(row.steps));
    success.y.push_back(row.success_rate);
    ret.y.push_back(row.episode_return);
    length.y.push_back(row.episode_length);
  }
  const std::vector<Panel> panels = {
      {"success rate", "environment steps", "fraction", {success}, true},
      {"episode return", "environment steps", "return", {ret}, false},
      {"episode length", "environment steps", "steps", {length}, true},
  };
  write_file_atomically(path, line_charts_svg(panels, "cubeswarm training: " + title));
}

}  // namespace cubeswarm::ppo
