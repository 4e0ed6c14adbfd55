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
#include "env/target.hpp"
#include "gnn/model_files.hpp"
#include "graph/file_io.hpp"
#include "study/morph.hpp"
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

// The models' labels, a family's models together and by radius (grids extending a study append theirs).
std::vector<std::string> model_labels(const std::vector<json>& rows) {
  const std::vector<std::string> families = in_order_of_appearance(rows, family_label);
  std::vector<std::tuple<std::size_t, double, std::size_t, std::string>> order;
  for (const json& row : rows) {
    const std::string label = model_label_of(row);
    if (std::any_of(order.begin(), order.end(), [&](const auto& o) { return std::get<3>(o) == label; })) continue;
    const std::size_t family = std::find(families.begin(), families.end(), family_label(row)) - families.begin();
    order.emplace_back(family, number(row, "radius"), order.size(), label);
  }
  std::sort(order.begin(), order.end());
  std::vector<std::string> labels;
  for (const auto& o : order) labels.push_back(std::get<3>(o));
  return labels;
}

std::vector<int> repair_perturbations(const std::vector<json>& rows) {
  std::set<int> ms;
  const std::string prefix = "repair_moves_m";
  for (const json& row : rows)
    for (const auto& [key, value] : row.items())
      if (key.rfind(prefix, 0) == 0) ms.insert(std::stoi(key.substr(prefix.size())));
  return {ms.begin(), ms.end()};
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
  const std::string path = options.out_dir + "/morph.svg";
  write_file_atomically(path, env::render_animation_svg(morph.frames, render));
  return path;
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

}  // namespace

std::vector<std::string> write_study_figures(const std::vector<json>& rows, const StudyFigureOptions& options) {
  if (rows.empty()) throw std::invalid_argument("the results table has no rows (no finished runs)");
  fs::create_directories(options.out_dir);
  std::vector<std::string> written = {model_size_table(options), summary_table(rows, options)};
  if (const std::string morph = morph_figure(rows, options); !morph.empty()) written.push_back(morph);
  return written;
}

}  // namespace cubeswarm::study
