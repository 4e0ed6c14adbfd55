#include "env/render.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "env/overlap.hpp"
#include "env/svg.hpp"
#include "graph/ensemble.hpp"

namespace cubeswarm::env {
namespace {

constexpr const char* kCubeStyle = R"(fill="#4f81bd" stroke="#1f3b5c" stroke-width="1.5" rx="3")";
constexpr const char* kIndexStyle = R"(fill="white" font-family="sans-serif" font-weight="bold")";
constexpr const char* kOutlineStyle = R"(stroke="#d62728" stroke-width="3" stroke-linecap="round")";

// Pixel frame: grid cell (x, y) has its top-left corner at pixel (left(x), top(y)); y grows upwards.
struct Frame {
  graph::Bounds bounds;
  double cell, margin, title_height, min_width;
  double grid_width() const { return 2 * margin + bounds.width() * cell; }
  double width() const { return std::max(grid_width(), min_width); }
  double left(int x) const { return (width() - grid_width()) / 2 + margin + (x - bounds.min_x) * cell; }
  double top(int y) const { return title_height + margin + (bounds.max_y - y) * cell; }
  double height() const { return title_height + 2 * margin + bounds.height() * cell; }
};

// The target's cells where it covers the most cubes of `cells`.
std::vector<graph::Cell> placed_target(const std::vector<graph::Cell>& target, const std::vector<graph::Cell>& cells) {
  OverlapTracker tracker(target);
  tracker.reset(cells);
  const Placement p = tracker.best_placement();
  std::vector<graph::Cell> placed;
  for (graph::Cell q : target) placed.push_back(graph::apply_symmetry(p.symmetry, q) + p.translation);
  return placed;
}

// Outline of a set of cells: every cell side without a neighbour in the set.
void draw_outline(Svg& svg, const Frame& f, const std::vector<graph::Cell>& cells) {
  const std::set<graph::Cell> in(cells.begin(), cells.end());
  for (graph::Cell c : cells) {
    const double x0 = f.left(c.x), y0 = f.top(c.y), x1 = x0 + f.cell, y1 = y0 + f.cell;
    if (!in.count(c + graph::Cell{1, 0})) svg.line(x1, y0, x1, y1, kOutlineStyle);
    if (!in.count(c + graph::Cell{-1, 0})) svg.line(x0, y0, x0, y1, kOutlineStyle);
    if (!in.count(c + graph::Cell{0, 1})) svg.line(x0, y0, x1, y0, kOutlineStyle);
    if (!in.count(c + graph::Cell{0, -1})) svg.line(x0, y1, x1, y1, kOutlineStyle);
  }
}

std::string discrete_animation(const std::string& attribute, const std::vector<double>& values, double seconds) {
  std::string list, times;
  for (std::size_t k = 0; k < values.size(); ++k) {
    list += (k ? ";" : "") + svg_number(values[k]);
    times += (k ? ";" : "") + svg_number(double(k) / values.size());
  }
  return "<animate attributeName=\"" + attribute + "\" values=\"" + list + "\" keyTimes=\"" + times +
         "\" dur=\"" + svg_number(seconds) + "s\" calcMode=\"discrete\" repeatCount=\"indefinite\"/>";
}

}  // namespace

std::string render_svg(const std::vector<graph::Cell>& cells, const RenderOptions& options) {
  return render_animation_svg({cells}, options);
}

std::string render_animation_svg(const std::vector<std::vector<graph::Cell>>& frames, const RenderOptions& options) {
  if (frames.empty()) throw std::invalid_argument("render: no configuration given");
  const std::size_t n = frames[0].size();
  std::vector<graph::Cell> all;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (frames[k].size() != n)
      throw std::invalid_argument("render: configuration " + std::to_string(k + 1) + " has " +
                                  std::to_string(frames[k].size()) + " cubes, the first has " + std::to_string(n));
    all.insert(all.end(), frames[k].begin(), frames[k].end());
  }
  std::vector<graph::Cell> outline;
  if (options.target) {
    outline = placed_target(*options.target, frames.back());
    all.insert(all.end(), outline.begin(), outline.end());
  }
  const double cell = options.cell_pixels;
  const double title_font = cell * 0.45;
  const Frame f{graph::bounds_of(all), cell, cell / 2, options.title.empty() ? 0 : cell,
                0.6 * title_font * double(options.title.size()) + cell};  // ~0.6 em per character
  Svg svg(f.width(), f.height());
  svg.rect(0, 0, f.width(), f.height(), R"(fill="white")");
  if (!options.title.empty())
    svg.text(f.width() / 2, cell * 0.7, options.title,
             R"(font-family="sans-serif" font-size=")" + svg_number(title_font) + "\"");
  const double pad = cell * 0.06, font = cell * 0.42;
  const std::string index_style = std::string(kIndexStyle) + " font-size=\"" + svg_number(font) + "\"";
  const double total = options.seconds_per_frame * double(frames.size());
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> xs, ys, tx, ty;
    for (const auto& frame : frames) {
      xs.push_back(f.left(frame[i].x) + pad);
      ys.push_back(f.top(frame[i].y) + pad);
      tx.push_back(f.left(frame[i].x) + cell / 2);
      ty.push_back(f.top(frame[i].y) + cell / 2 + font * 0.35);
    }
    const std::string label = std::to_string(i);
    if (frames.size() == 1) {
      svg.rect(xs[0], ys[0], cell - 2 * pad, cell - 2 * pad, kCubeStyle);
      svg.text(tx[0], ty[0], label, index_style);
      continue;
    }
    svg.raw("<rect x=\"" + svg_number(xs[0]) + "\" y=\"" + svg_number(ys[0]) + "\" width=\"" +
            svg_number(cell - 2 * pad) + "\" height=\"" + svg_number(cell - 2 * pad) + "\" " + kCubeStyle + ">" +
            discrete_animation("x", xs, total) + discrete_animation("y", ys, total) + "</rect>");
    svg.raw("<text x=\"" + svg_number(tx[0]) + "\" y=\"" + svg_number(ty[0]) + "\" text-anchor=\"middle\" " +
            index_style + ">" + escape_xml(label) + discrete_animation("x", tx, total) +
            discrete_animation("y", ty, total) + "</text>");
  }
  if (!outline.empty()) draw_outline(svg, f, outline);
  return svg.str();
}

}  // namespace cubeswarm::env
