#include "ppo/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "graph/file_io.hpp"

namespace cubeswarm::ppo {
namespace {

// `v` into a field of the log; false when a counter's value is not a whole number it can hold (converting
// 1e300 or NaN to an integer is undefined).
template <class Field>
bool assign(Field& field, double v) {
  if constexpr (std::is_integral_v<Field>) {
    const double limit = std::ldexp(1.0, std::numeric_limits<Field>::digits);  // max + 1, exact in a double
    if (!(v >= double(std::numeric_limits<Field>::min()) && v < limit) || v != std::trunc(v)) return false;
  }
  field = Field(v);
  return true;
}

// One table of columns serves writing and reading.
struct Column {
  std::string name;
  std::function<double(const UpdateLog&)> get;
  std::function<bool(UpdateLog&, double)> set;  // false: out of the field's range
};
#define CUBESWARM_COLUMN(field) \
  Column { #field, [](const UpdateLog& r) { return double(r.field); }, [](UpdateLog& r, double v) { return assign(r.field, v); } }
const std::vector<Column>& columns() {
  static const std::vector<Column> table = {
      CUBESWARM_COLUMN(update),         CUBESWARM_COLUMN(steps),
      CUBESWARM_COLUMN(seconds),        CUBESWARM_COLUMN(policy_loss),
      CUBESWARM_COLUMN(value_loss),     CUBESWARM_COLUMN(entropy_loss),
      CUBESWARM_COLUMN(approx_kl),      CUBESWARM_COLUMN(clip_fraction),
      CUBESWARM_COLUMN(first_ratio_error), CUBESWARM_COLUMN(minibatch_steps),
      CUBESWARM_COLUMN(explained_variance), CUBESWARM_COLUMN(episodes),
      CUBESWARM_COLUMN(episode_return), CUBESWARM_COLUMN(episode_length),
      CUBESWARM_COLUMN(success_rate),   CUBESWARM_COLUMN(steps_per_second),
      CUBESWARM_COLUMN(env_seconds),    CUBESWARM_COLUMN(label_seconds),
      CUBESWARM_COLUMN(rollout_forward_seconds), CUBESWARM_COLUMN(update_forward_seconds),
      CUBESWARM_COLUMN(backward_seconds), CUBESWARM_COLUMN(optimizer_seconds),
      CUBESWARM_COLUMN(flops),          CUBESWARM_COLUMN(imitation_loss),
      CUBESWARM_COLUMN(optimal_action_share), CUBESWARM_COLUMN(labelled_states),
      CUBESWARM_COLUMN(greedy_success_rate), CUBESWARM_COLUMN(greedy_loop_rate),
      CUBESWARM_COLUMN(reversal_share), CUBESWARM_COLUMN(reversal_loss),
      CUBESWARM_COLUMN(greedy_revisit_share), CUBESWARM_COLUMN(greedy_policy_loss),
      CUBESWARM_COLUMN(start_random_share), CUBESWARM_COLUMN(random_growth_success),
      CUBESWARM_COLUMN(validation_success), CUBESWARM_COLUMN(validation_seconds),
      CUBESWARM_COLUMN(validation_average_success), CUBESWARM_COLUMN(loop_rate),
      CUBESWARM_COLUMN(self_imitation_loss), CUBESWARM_COLUMN(self_imitation_positive),
      CUBESWARM_COLUMN(self_imitation_states),
  };
  static const std::vector<Column> with_levels = [] {
    std::vector<Column> all = table;
    for (int k = 0; k < kLoggedLevels; ++k) {  // start_share_m1, …, start_share_m4096, then success_m1, …
      all.push_back({"start_share_m" + std::to_string(1 << k),
                     [k](const UpdateLog& r) { return r.start_share[k]; },
                     [k](UpdateLog& r, double v) { return assign(r.start_share[k], v); }});
    }
    for (int k = 0; k < kLoggedLevels; ++k) {
      all.push_back({"success_m" + std::to_string(1 << k),
                     [k](const UpdateLog& r) { return r.level_success[k]; },
                     [k](UpdateLog& r, double v) { return assign(r.level_success[k], v); }});
    }
    return all;
  }();
  return with_levels;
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
  // Columns by name: columns this version does not log (older runs') are skipped, and columns an
  // older file lacks keep their defaults, so the metrics of earlier runs stay readable.
  std::string line, cell;
  std::getline(in, line);
  std::vector<const Column*> layout;
  for (std::stringstream header(line); std::getline(header, cell, ',');) {
    const Column* column = nullptr;
    for (const Column& c : columns())
      if (c.name == cell) column = &c;
    layout.push_back(column);
  }
  std::vector<UpdateLog> log;
  for (int number = 2; std::getline(in, line); ++number) {
    std::stringstream ss(line);
    UpdateLog row;
    std::size_t c = 0;
    for (; std::getline(ss, cell, ',') && c < layout.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0')
        throw std::runtime_error(path + ":" + std::to_string(number) + ": column " + std::to_string(c + 1) +
                                 " is not a number");
      if (layout[c] && !layout[c]->set(row, v))
        throw std::runtime_error(path + ":" + std::to_string(number) + ": column " + std::to_string(c + 1) + " (" +
                                 layout[c]->name + ") = " + cell + " is not a count");
    }
    if (c != layout.size())
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " + std::to_string(layout.size()) +
                               " columns");
    if (row.update <= up_to_update) log.push_back(row);
  }
  return log;
}

}  // namespace cubeswarm::ppo
