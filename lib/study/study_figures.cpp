#include "study/study_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include <unistd.h>

#include "env/render.hpp"
#include "env/solver.hpp"
#include "gnn/model_files.hpp"
#include "graph/file_io.hpp"
#include "ppo/metrics.hpp"
#include "study/morph.hpp"
#include "ppo/plot.hpp"
#include "study/sweep.hpp"

namespace cubeswarm::study {

using namespace cubeswarm::ppo;  // the layer below: configs, training, evaluation
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const double kNaN = std::nan("");

double number(const json& row, const std::string& key) {
  if (!row.contains(key)) throw std::invalid_argument("results row lacks the column \"" + key + "\"");
  return row.at(key).is_number() ? row.at(key).get<double>() : kNaN;
}

std::string text(const json& row, const std::string& key) {
  if (!row.contains(key) || !row.at(key).is_string())
    throw std::invalid_argument("results row lacks the text column \"" + key + "\"");
  return row.at(key).get<std::string>();
}

gnn::ModelConfig model_of(const json& row) {
  gnn::ModelConfig m;
  m.family = text(row, "family");
  m.kernel = int(number(row, "kernel"));
  m.variant = text(row, "variant");
  std::stringstream channels(text(row, "channels"));
  for (std::string c; std::getline(channels, c, '-');) m.channels.push_back(std::stoll(c));
  return m;
}

// "cnn 3×3" (the paper's series: one per tying and kernel, sorted by radius).
std::string family_label(const json& row) {
  const int k = int(number(row, "kernel"));
  std::string label = text(row, "family") + " " + std::to_string(k) + "×" + std::to_string(k);
  if (text(row, "variant") != "exact") label += " (" + text(row, "variant") + ")";
  return label;
}

std::string run_dir(const StudyFigureOptions& options, const json& row) {
  return options.runs_dir + "/" + run_subdir(text(row, "target"), model_of(row), std::uint64_t(number(row, "seed")));
}

// Linear interpolation between order statistics (NumPy's default); NaN for no values.
double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = std::size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v[i];
}

template <class Item, class Key>
std::vector<Key> in_order_of_appearance(const std::vector<Item>& items, Key (*key)(const Item&)) {
  std::vector<Key> keys;
  for (const Item& item : items)
    if (std::find(keys.begin(), keys.end(), key(item)) == keys.end()) keys.push_back(key(item));
  return keys;
}
std::string target_of(const json& row) { return text(row, "target"); }
std::string model_label_of(const json& row) { return model_label(model_of(row)); }
std::string family_of(const json& row) { return family_label(row); }

// The models' labels, a family's models together and by radius (grids extending a study append theirs).
std::vector<std::string> model_labels(const std::vector<json>& rows) {
  const std::vector<std::string> families = in_order_of_appearance(rows, family_of);
  std::vector<std::tuple<std::size_t, double, std::size_t, std::string>> order;
  for (const json& row : rows) {
    const std::string label = model_label_of(row);
    if (std::any_of(order.begin(), order.end(), [&](const auto& o) { return std::get<3>(o) == label; })) continue;
    const std::size_t family = std::find(families.begin(), families.end(), family_of(row)) - families.begin();
    order.emplace_back(family, number(row, "radius"), order.size(), label);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::string> labels;
  for (const auto& o : order) labels.push_back(std::get<3>(o));
  return labels;
}

// Median and quartiles of y over groups of rows, against x: one point per distinct x.
Series quartile_series(const std::string& label, const std::map<double, std::vector<double>>& values_at_x) {
  Series s;
  s.label = label;
  s.markers = true;
  for (const auto& [x, values] : values_at_x) {
    s.x.push_back(x);
    s.y.push_back(quantile(values, 0.5));
    s.low.push_back(quantile(values, 0.25));
    s.high.push_back(quantile(values, 0.75));
  }
  return s;
}

std::string write_svg(const std::string& out_dir, const std::string& name, const std::string& svg) {
  const std::string path = out_dir + "/" + name;
  write_file_atomically(path, svg);
  return path;
}

// Fig. 4: one metric against the local radius, a panel per target and a series per family.
std::string locality_figure(const std::vector<json>& rows, const StudyFigureOptions& options, const std::string& name,
                            const std::string& column, const std::string& y_label, double min_success) {
  double max_radius = 4;  // the paper's axis, wider when the grid goes further
  for (const json& row : rows) max_radius = std::max(max_radius, number(row, "radius"));
  std::vector<Panel> panels;
  for (const std::string& target : in_order_of_appearance(rows, target_of)) {
    Panel panel{target, "local radius", y_label, {}, column == "success_rate", 0.5, max_radius + 0.5};
    if (column == "success_rate") panel.y_top_at_least = 1;
    const std::vector<std::string> families = in_order_of_appearance(rows, family_of);
    for (std::size_t k = 0; k < families.size(); ++k) {
      // Families side by side around each radius, so that equal values do not hide each other.
      const double dodge = 0.08 * (double(k) - 0.5 * double(families.size() - 1));
      std::map<double, std::vector<double>> by_radius;
      for (const json& row : rows)
        if (target_of(row) == target && family_label(row) == families[k] && number(row, "success_rate") >= min_success)
          by_radius[number(row, "radius") + dodge].push_back(number(row, column));
      if (by_radius.empty()) continue;
      panel.series.push_back(quartile_series(families[k], by_radius));
      panel.series.back().colour = palette_colour(k);  // the same colour for a family in every panel
    }
    if (column == "moves_per_cube" && std::isfinite(paper_moves_per_cube(target))) {
      Series paper{"paper, best model (mr 5×5, r = 4)", {4}, {paper_moves_per_cube(target)}, {}, {}, "#888", true};
      panel.series.push_back(paper);
    }
    panels.push_back(panel);
  }
  std::string title = "median and quartiles over seeds";
  if (min_success > 0) title += "; runs with success rate >= " + std::to_string(int(std::lround(100 * min_success))) + "%";
  return write_svg(options.out_dir, name, line_charts_svg(panels, title));
}

// Each row's metrics.csv, read once for both training figures.
std::vector<std::vector<UpdateLog>> training_logs(const std::vector<json>& rows, const StudyFigureOptions& options) {
  std::vector<std::vector<UpdateLog>> logs;
  for (const json& row : rows) logs.push_back(read_metrics_csv(run_dir(options, row) + "/metrics.csv", 1 << 30));
  return logs;
}

// Fig. 5: a training metric against environment steps, median and quartiles over seeds.
std::string training_figure(const std::vector<json>& rows, const std::vector<std::vector<UpdateLog>>& logs,
                            const StudyFigureOptions& options, const std::string& name, double UpdateLog::*metric,
                            const std::string& y_label) {
  const std::vector<std::string> labels = model_labels(rows);
  std::vector<Panel> panels;
  for (const std::string& target : in_order_of_appearance(rows, target_of)) {
    Panel panel{target, "environment steps", y_label, {}, false};
    if (metric == &UpdateLog::success_rate) panel.y_top_at_least = 1;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      std::map<double, std::vector<double>> by_steps;
      for (std::size_t r = 0; r < rows.size(); ++r) {
        if (target_of(rows[r]) != target || model_label_of(rows[r]) != labels[k]) continue;
        for (const UpdateLog& log : logs[r]) by_steps[double(log.steps)].push_back(log.*metric);
      }
      if (by_steps.empty()) continue;
      Series s = quartile_series(labels[k], by_steps);
      s.markers = false;
      s.colour = palette_colour(k);
      panel.series.push_back(s);
    }
    panels.push_back(panel);
  }
  return write_svg(options.out_dir, name, line_charts_svg(panels, "training episodes; median (line) and quartiles (band) over seeds"));
}

std::vector<int> repair_perturbations(const std::vector<json>& rows) {
  std::set<int> ms;
  const std::string prefix = "repair_moves_m";
  for (const json& row : rows)
    for (const auto& [key, value] : row.items())
      if (key.rfind(prefix, 0) == 0) ms.insert(std::stoi(key.substr(prefix.size())));
  return {ms.begin(), ms.end()};
}

// Fig. 6: moves to repair m random moves, for runs that repair at least min_success of the starts.
std::string repair_figure(const std::vector<json>& rows, const StudyFigureOptions& options) {
  const std::vector<int> ms = repair_perturbations(rows);
  const std::vector<std::string> labels = model_labels(rows);
  std::vector<Panel> panels;
  for (const std::string& target : in_order_of_appearance(rows, target_of)) {
    Panel panel{target, "perturbation m (random moves)", "moves to repair", {}, true};
    std::map<double, std::vector<double>> optimum;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const std::string& label = labels[k];
      std::map<double, std::vector<double>> by_m;
      for (const json& row : rows) {
        if (target_of(row) != target || model_label_of(row) != label) continue;
        for (int m : ms) {
          const std::string suffix = "_m" + std::to_string(m);
          // Grids without this m (or without a repair test) share the table.
          if (!row.contains("repair_success" + suffix) || number(row, "repair_success" + suffix) < options.repair_min_success)
            continue;
          by_m[m].push_back(number(row, "repair_moves" + suffix));
          optimum[m].push_back(number(row, "repair_optimal_moves" + suffix));
        }
      }
      if (by_m.empty()) continue;
      panel.series.push_back(quartile_series(label, by_m));
      panel.series.back().colour = palette_colour(k);
    }
    if (!optimum.empty()) {
      Series exact = quartile_series("exact optimum (same starts)", optimum);
      exact.low.clear(), exact.high.clear();
      exact.colour = "#444", exact.dashed = true;
      panel.series.push_back(exact);
    }
    Series m_line{"m (the moves that perturbed it)", {}, {}, {}, {}, "#aaa", false, true};
    for (int m : ms) m_line.x.push_back(m), m_line.y.push_back(m);
    panel.series.push_back(m_line);
    panels.push_back(panel);
  }
  char title[160];
  std::snprintf(title, sizeof title, "median and quartiles over seeds of runs repairing >= %.0f%% of the starts",
                100 * options.repair_min_success);
  return write_svg(options.out_dir, "fig6-repair.svg", line_charts_svg(panels, title));
}

// The best run (success, then fewest moves) of `label` on `target`, or null.
const json* best_run(const std::vector<json>& rows, const std::string& target, const std::string& label) {
  const json* best = nullptr;
  for (const json& row : rows) {
    if (target_of(row) != target || model_label_of(row) != label) continue;
    auto key = [](const json& r) {
      const double moves = number(r, "moves_per_cube");
      return std::make_pair(number(r, "success_rate"), std::isfinite(moves) ? -moves : -1e300);
    };
    if (!best || key(row) > key(*best)) best = &row;
  }
  return best;
}

std::string morph_figure(const std::vector<json>& rows, const StudyFigureOptions& options) {
  if (options.morph_targets.size() < 2) return "";
  std::string label = options.morph_model;
  if (label.empty()) {  // of the labels with runs on every target of the chain, the best in mean success
    double best = -1;
    for (const std::string& candidate : model_labels(rows)) {
      double sum = 0;
      int n = 0;
      std::set<std::string> covered;
      for (const json& row : rows)
        if (model_label_of(row) == candidate &&
            std::find(options.morph_targets.begin() + 1, options.morph_targets.end(), target_of(row)) !=
                options.morph_targets.end())
          sum += number(row, "success_rate"), ++n, covered.insert(target_of(row));
      const std::set<std::string> needed(options.morph_targets.begin() + 1, options.morph_targets.end());
      if (covered == needed && sum / n > best) best = sum / n, label = candidate;
    }
  }
  std::vector<std::string> dirs;
  for (std::size_t i = 1; i < options.morph_targets.size(); ++i) {
    const json* run = best_run(rows, options.morph_targets[i], label);
    if (!run || !fs::exists(run_dir(options, *run) + "/model/model.json")) return "";
    dirs.push_back(run_dir(options, *run));
  }
  EvalConfig config;
  config.mode = options.morph_mode;
  const MorphResult morph = morph_chain(env::resolve_target(options.morph_targets.front()), dirs, config, std::nullopt);
  env::RenderOptions render;
  render.title = morph.title + " — " + label + ", " + to_string(options.morph_mode);
  render.seconds_per_frame = 0.25;
  return write_svg(options.out_dir, "morph.svg", env::render_animation_svg(morph.frames, render));
}

// Table 1: SPEC §5's layouts, counted by creating each model and reading it back as `cubeswarm info` does.
std::string model_size_table(const StudyFigureOptions& options) {
  struct Layout {
    const char* family;
    int kernel;
    std::vector<std::int64_t> channels;
    long paper;
  };
  const std::vector<Layout> layouts = {
      {"cnn", 3, {1, 8192, 32}, 344195},          {"cnn", 3, {1, 64, 512, 32}, 312579},
      {"cnn", 3, {1, 64, 256, 128, 32}, 447619},  {"cnn", 3, {1, 64, 128, 128, 64, 32}, 298051},
      {"cnn", 3, {1, 64, 256, 128, 64, 32}, 519363}, {"rot", 3, {1, 8192, 32}, 295043},
      {"rot", 3, {1, 64, 512, 32}, 115587},       {"rot", 3, {1, 64, 256, 128, 32}, 152323},
      {"rot", 3, {1, 64, 256, 128, 64, 32}, 174915}, {"mr", 5, {1, 8192, 32}, 589987},
      {"mr", 5, {1, 64, 512, 32}, 492707}};
  std::ostringstream md;
  md << "| family | k | layout | radius | parameters (cubeswarm info) | paper's Table 1 | float32 size |\n"
     << "|---|---|---|---|---|---|---|\n";
  const fs::path scratch = fs::temp_directory_path() / ("cubeswarm-table1-" + std::to_string(::getpid()));
  for (const Layout& layout : layouts) {
    const gnn::ModelConfig config{layout.family, layout.kernel, layout.channels, "exact"};
    gnn::create_model(config, 0, scratch.string());
    const json info = gnn::model_info(scratch.string());
    std::string channels;
    for (std::int64_t c : layout.channels) channels += (channels.empty() ? "" : ", ") + std::to_string(c);
    char size[32];
    std::snprintf(size, sizeof size, "%.2f MB", 4.0 * info.at("parameters").get<double>() / 1e6);
    md << "| " << layout.family << " | " << layout.kernel << "×" << layout.kernel << " | [" << channels << "] | "
       << info.at("radius") << " | " << info.at("parameters") << " | " << layout.paper << " | " << size << " |\n";
  }
  fs::remove_all(scratch);
  md << "\nThe paper's two mr rows hold 33 parameters more than its text describes (one extra 32→1 linear map; SPEC §5).\n";
  const std::string path = options.out_dir + "/table1-model-sizes.md";
  write_file_atomically(path, md.str());
  return path;
}

std::string cell(double v, const char* format) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// One row per target and model: medians over seeds, with the range of the success rate.
std::string summary_table(const std::vector<json>& rows, const StudyFigureOptions& options) {
  const std::vector<int> ms = repair_perturbations(rows);
  std::ostringstream md;
  md << "| target | model | radius | seeds | success (median, min–max) | moves/cube | optimum/cube |"
     << " moves / optimum (median, min–max) | sample success | unstuck success | optimal moves | labelled states |";
  for (int m : ms) md << " repair m=" << m << " |";
  md << " train time |\n|---|---|---|---|---|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < ms.size(); ++i) md << "---|";
  md << "---|\n";
  const std::vector<std::string> labels = model_labels(rows);
  for (const std::string& target : in_order_of_appearance(rows, target_of))
    for (const std::string& label : labels) {
      std::map<std::string, std::vector<double>> columns;
      int seeds = 0, radius = 0;
      for (const json& row : rows) {
        if (target_of(row) != target || model_label_of(row) != label) continue;
        ++seeds;
        radius = int(number(row, "radius"));
        for (const auto& [key, value] : row.items())
          if (value.is_number() || value.is_null()) columns[key].push_back(number(row, key));
      }
      if (seeds == 0) continue;
      auto median = [&](const std::string& key) { return columns.count(key) ? quantile(columns[key], 0.5) : kNaN; };
      const std::vector<double>& success = columns["success_rate"];
      const std::vector<double>& ratio = columns["optimal_ratio"];
      md << "| " << target << " | " << label << " | " << radius << " | " << seeds << " | "
         << cell(100 * median("success_rate"), "%.1f%%") << " (" << cell(100 * quantile(success, 0), "%.1f") << "–"
         << cell(100 * quantile(success, 1), "%.1f") << ") | " << cell(median("moves_per_cube"), "%.2f") << " | "
         << cell(median("optimal_moves_per_cube"), "%.2f") << " | " << cell(median("optimal_ratio"), "%.2f") << " ("
         << cell(quantile(ratio, 0), "%.2f") << "–" << cell(quantile(ratio, 1), "%.2f") << ") | "
         << cell(100 * median("success_rate_sample"), "%.1f%%") << " | "
         << cell(100 * median("success_rate_unstuck"), "%.1f%%") << " | "
         << cell(100 * median("optimal_move_share"), "%.1f%%") << " | " << cell(median("labelled_states"), "%.0f") << " |";
      for (int m : ms)
        md << " " << cell(median("repair_moves_m" + std::to_string(m)), "%.2f") << " ("
           << cell(100 * median("repair_success_m" + std::to_string(m)), "%.0f%%") << ") |";
      md << " " << cell(median("train_seconds"), "%.0f s") << " |\n";
    }
  md << "\nMedians over seeds. Moves per cube and moves / optimum over successful episodes (500 per run, greedy,\n"
        "masks from the local check at the model's radius); optimal moves: share of all executed greedy moves that\n"
        "were optimal; labelled states: states the exact solver labelled for the imitation loss; repair columns: moves to restore the target after m\n"
        "random moves (greedy, medians over seeds of each run's mean over its successes) and, in brackets, the\n"
        "median share of the perturbed starts repaired.\n";
  const std::string path = options.out_dir + "/summary.md";
  write_file_atomically(path, md.str());
  return path;
}

// --- Scaling figures (issue 11): metrics against the number of cubes N. ---

// "line" for line:N and line, "table" for table*k: the shape family a series follows over N.
std::string shape_family(const std::string& target) {
  return target.substr(0, std::min(target.find(':'), target.find('*')));
}
bool is_size_range(const std::string& target) { return target.find('-') != std::string::npos && target.rfind("line:", 0) == 0; }

// Sweep rows trained at their own size, then zero-shot evaluations (`cubeswarm eval --out`), each as
// one point: series label, N and the columns.
struct ScalePoint {
  std::string series;
  double cubes;
  const json* row;
};
std::vector<ScalePoint> scale_points(const std::vector<json>& rows, const std::vector<json>& zero_shot) {
  std::vector<ScalePoint> points;
  for (const json& row : rows)
    if (!is_size_range(text(row, "target")))
      points.push_back({shape_family(text(row, "target")) + ", own size · " + family_label(row), number(row, "cubes"), &row});
  for (const json& e : zero_shot)
    points.push_back({text(e, "trained_target") + ", zero-shot · " + family_label(e), number(e, "cubes"), &e});
  // Series of the small study alone (N <= 11, e.g. rot or other radii) have nothing to scale.
  std::set<std::string> scaled;
  for (const ScalePoint& p : points)
    if (p.cubes > env::kMaxSolverCubes) scaled.insert(p.series);
  points.erase(std::remove_if(points.begin(), points.end(), [&](const ScalePoint& p) { return !scaled.count(p.series); }),
               points.end());
  return points;
}

// Mean of `column` per N of one series (seeds together); NaN values are left out.
Series mean_series(const std::vector<ScalePoint>& points, const std::string& series, const std::string& column) {
  std::map<double, std::vector<double>> by_n;
  for (const ScalePoint& p : points)
    if (p.series == series && p.row->contains(column)) by_n[p.cubes].push_back(number(*p.row, column));
  Series s;
  s.label = series;
  s.markers = true;
  for (const auto& [n, values] : by_n) {
    double sum = 0;
    int finite = 0;
    for (double v : values)
      if (std::isfinite(v)) sum += v, ++finite;
    s.x.push_back(n);
    s.y.push_back(finite ? sum / finite : kNaN);
  }
  return s;
}

// Per-start references of the evaluations (the bound, the planner) for one shape family, mean over rows.
Series reference_series(const std::vector<ScalePoint>& points, const std::string& family, const std::string& column,
                        const std::string& label, bool total) {
  std::map<double, std::vector<double>> by_n;
  for (const ScalePoint& p : points)
    if (p.series.rfind(family, 0) == 0 && p.row->contains(column) && p.row->at(column).is_number())
      by_n[p.cubes].push_back(number(*p.row, column) * (total ? p.cubes : 1));
  Series s;
  s.label = label;
  s.dashed = true;
  for (const auto& [n, values] : by_n) s.x.push_back(n), s.y.push_back(quantile(values, 0.5));
  return s;
}

std::string series_of(const ScalePoint& p) { return p.series; }
std::vector<std::string> series_names(const std::vector<ScalePoint>& points) { return in_order_of_appearance(points, series_of); }

Panel scale_panel(const std::vector<ScalePoint>& points, const std::string& title, const std::string& column,
                  const std::string& y_label) {
  Panel panel{title, "cubes N", y_label, {}, true};
  const std::vector<std::string> names = series_names(points);
  for (std::size_t k = 0; k < names.size(); ++k) {
    panel.series.push_back(mean_series(points, names[k], column));
    panel.series.back().colour = palette_colour(k);
  }
  return panel;
}

std::string scaling_table(const std::vector<ScalePoint>& points, const std::string& out_dir) {
  std::ostringstream md;
  md << "| series | target | N | success | moves/cube | lower bound/cube | moves / lower bound | planner/cube |"
        " moves / planner | looped | frozen | train steps | train time |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<ScalePoint> sorted = points;  // series in order of appearance, each by N
  const std::vector<std::string> names = series_names(points);
  std::stable_sort(sorted.begin(), sorted.end(), [&](const ScalePoint& a, const ScalePoint& b) {
    const auto rank = [&](const ScalePoint& p) { return std::find(names.begin(), names.end(), p.series) - names.begin(); };
    return rank(a) != rank(b) ? rank(a) < rank(b) : a.cubes < b.cubes;
  });
  for (const ScalePoint& p : sorted) {
    const json& r = *p.row;
    auto value = [&](const char* key) { return r.contains(key) ? number(r, key) : kNaN; };
    md << "| " << p.series << " | " << text(r, "target") << " | " << p.cubes << " | " << cell(100 * value("success_rate"), "%.1f%%")
         << " | " << cell(value("moves_per_cube"), "%.2f") << " | " << cell(value("lower_bound_per_cube"), "%.2f") << " | "
         << cell(value("lower_bound_ratio"), "%.2f") << " | " << cell(value("planner_moves_per_cube"), "%.2f") << " | "
         << cell(value("planner_ratio"), "%.2f") << " | " << cell(value("looped_episodes"), "%.0f") << " | "
         << cell(value("frozen_starts"), "%.0f") << " | " << cell(value("steps"), "%.0f") << " | "
         << cell(value("train_seconds"), "%.0f s") << " |\n";
  }
  md << "\nGreedy evaluation; moves per cube and the ratios over successful episodes (moves / planner on the starts\n"
        "the planner was also given); lower bound and planner per cube over all starts (env/lower_bound.hpp,\n"
        "env/planner.hpp); looped: greedy episodes ended on a repeated configuration; frozen: starts without a\n"
        "legal move, left out of the success rate. Zero-shot rows: the model of the named training target run\n"
        "unchanged on a target of another size (no train steps of their own).\n";
  const std::string path = out_dir + "/scaling.md";
  write_file_atomically(path, md.str());
  return path;
}

}  // namespace

double paper_moves_per_cube(const std::string& target) {
  static const std::map<std::string, double> reported = {{"line", 1.89}, {"table", 2.17}, {"chair", 1.43}, {"sunshield", 1.01}};
  const auto it = reported.find(target);
  return it == reported.end() ? kNaN : it->second;
}

std::vector<std::string> write_study_figures(const std::vector<json>& rows, const StudyFigureOptions& options) {
  if (rows.empty()) throw std::invalid_argument("the results table has no rows (no finished runs)");
  fs::create_directories(options.out_dir);
  const std::vector<std::vector<UpdateLog>> logs = training_logs(rows, options);
  std::vector<std::string> written = {
      locality_figure(rows, options, "fig4-success.svg", "success_rate", "success rate", 0),
      locality_figure(rows, options, "fig4-moves.svg", "moves_per_cube", "moves per cube", options.moves_min_success),
      locality_figure(rows, options, "fig4-optimal-ratio.svg", "optimal_ratio", "moves / exact optimum",
                      options.moves_min_success),
      training_figure(rows, logs, options, "fig5-return.svg", &UpdateLog::episode_return, "mean episode return"),
      training_figure(rows, logs, options, "fig5-success.svg", &UpdateLog::success_rate, "training success rate"),
      repair_figure(rows, options),
      model_size_table(options),
      summary_table(rows, options)};
  if (const std::string morph = morph_figure(rows, options); !morph.empty()) written.push_back(morph);
  return written;
}

std::vector<std::string> write_scaling_figures(const std::vector<json>& rows, const std::vector<json>& zero_shot,
                                               const std::string& out_dir) {
  const std::vector<ScalePoint> all = scale_points(rows, zero_shot);
  if (all.empty()) throw std::invalid_argument("no rows to draw against N (only size-range runs and no zero-shot results)");
  fs::create_directories(out_dir);
  // The figures span the study's sizes up to kFigureCubes (the n² references would flatten them); the
  // table lists every point.
  constexpr double kFigureCubes = 100;
  std::vector<ScalePoint> points;
  for (const ScalePoint& p : all)
    if (p.cubes <= kFigureCubes) points.push_back(p);
  auto svg = [&](const std::string& name, const std::vector<Panel>& panels, const std::string& title) {
    return write_svg(out_dir, name, line_charts_svg(panels, title));
  };
  Panel success = scale_panel(points, "greedy success", "success_rate", "success rate");
  success.y_top_at_least = 1;
  Panel per_cube = scale_panel(points, "moves per cube", "moves_per_cube", "moves per cube (successes)");
  Panel total = scale_panel(points, "moves per episode", "moves_per_cube", "moves (successes)");
  // Totals: moves per cube times N, point by point.
  for (Series& s : total.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) s.y[i] *= s.x[i];
  double n_max = 0;
  for (const ScalePoint& p : points) n_max = std::max(n_max, p.cubes);
  Series sung{"Sung et al. 2015 (line, measured): 0.68·n²"}, worst{"worst case O(n²), drawn as n²"};
  for (double n = 9; n <= n_max + 1e-9; n += std::max(1.0, (n_max - 9) / 40)) {
    sung.x.push_back(n), sung.y.push_back(0.68 * n * n);
    worst.x.push_back(n), worst.y.push_back(n * n);
  }
  sung.dashed = worst.dashed = true;
  sung.colour = "#555555", worst.colour = "#999999";
  total.series.push_back(sung);
  total.series.push_back(worst);
  // The line's references (the family every size of the study has).
  const std::string family = "line";
  for (auto [panel, is_total] : {std::pair<Panel*, bool>{&per_cube, false}, {&total, true}}) {
    panel->series.push_back(reference_series(points, family, "lower_bound_per_cube", family + ": lower bound (mean of starts)", is_total));
    panel->series.back().colour = "#000000";
    panel->series.push_back(reference_series(points, family, "planner_moves_per_cube", family + ": planner (mean of starts)", is_total));
    panel->series.back().colour = "#8c564b";
  }
  std::vector<ScalePoint> trained;
  for (const ScalePoint& p : points)
    if (p.row->contains("steps")) trained.push_back(p);
  std::vector<std::string> written = {
      svg("scale-success.svg", {success}, "Greedy success against N"),
      svg("scale-moves.svg", {per_cube, total}, "Moves against N (dashed: references)"),
      svg("scale-ratios.svg",
          {scale_panel(points, "moves / lower bound", "lower_bound_ratio", "moves / lower bound"),
           scale_panel(points, "moves / planner", "planner_ratio", "moves / planner (same starts)")},
          "Moves against the lower bound and the planner"),
      scaling_table(all, out_dir)};
  if (!trained.empty())
    written.insert(written.end() - 1, svg("scale-cost.svg",
                                          {scale_panel(trained, "training steps", "steps", "environment steps"),
                                           scale_panel(trained, "training wall time", "train_seconds", "seconds (one thread)")},
                                          "Training cost against N"));
  return written;
}

std::vector<std::string> write_swarm_figures(const std::vector<json>& results, const std::string& out_dir) {
  if (results.empty()) throw std::invalid_argument("no swarm results to draw");
  // One series per voting mode, points sorted by N; null values (no success) are gaps.
  std::map<std::string, std::map<double, const json*>> by_mode;
  for (const json& r : results) {
    if (!r.contains("cubes") || !r.contains("voting") || !r.contains("moves_per_round"))
      throw std::invalid_argument("a swarm result without cubes, voting or moves_per_round");
    // One series per shape family (line:N, SHAPE*k) and voting mode.
    const std::string target = r.value("target", "");
    const std::string family = target.substr(0, std::min(target.find(':'), target.find('*')));
    const std::string mode = family + ", " + r["voting"].get<std::string>() +
                             (r.contains("gate") ? " voting, gate " + r["gate"].dump() : " voting");
    by_mode[mode][r["cubes"].get<double>()] = &r;
  }
  auto panel = [&](const std::string& title, const std::string& key, const std::string& y_label) {
    Panel p;
    p.title = title, p.x_label = "cubes N", p.y_label = y_label;
    for (const auto& [mode, points] : by_mode) {
      Series s;
      s.label = mode;
      s.markers = true;
      for (const auto& [n, r] : points) {
        s.x.push_back(n);
        s.y.push_back((*r)[key].is_number() ? (*r)[key].get<double>() : NAN);
      }
      p.series.push_back(std::move(s));
    }
    return p;
  };
  Panel parallel = panel("moves per round", "moves_per_round", "moves per round with a move (all episodes)");
  parallel.y_from_zero = true;
  Panel success = panel("success", "success_rate", "success rate");
  success.y_top_at_least = 1;
  success.y_from_zero = true;
  Panel makespan = panel("makespan / moves", "makespan_ratio", "rounds with a move / moves (successes)");
  makespan.y_from_zero = true;
  fs::create_directories(out_dir);
  return {write_svg(out_dir, "swarm-parallelism.svg",
                    line_charts_svg({parallel, success, makespan}, "Decentralised runtime against N (same model, same starts)"))};
}

}  // namespace cubeswarm::study
