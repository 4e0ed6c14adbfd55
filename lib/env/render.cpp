#include "env/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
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
std::vector<graph::Cell> placed_target(const std::vector<graph::Cell>& target, const std::vector<graph::Cell>& cells,
                                       const graph::Lattice& lattice) {
  OverlapTracker tracker(target, lattice);
  tracker.reset(cells);
  const Placement p = tracker.best_placement();
  std::vector<graph::Cell> placed;
  for (graph::Cell q : target) placed.push_back(lattice.apply(p.symmetry, q) + p.translation);
  return placed;
}

// Isometric projection, viewed along -(1, 1, 1): screen right (1, 0, -1)/√2, screen up (-1, 2, -1)/√6.
struct Isometric {
  double scale, origin_x = 0, origin_y = 0;
  std::pair<double, double> at(double x, double y, double z) const {
    return {origin_x + scale * (x - z) / std::sqrt(2.0), origin_y - scale * (2 * y - x - z) / std::sqrt(6.0)};
  }
};

constexpr const char* kTopStyle = R"(fill="#8fb3de" stroke="#1f3b5c" stroke-width="1" stroke-linejoin="round")";
constexpr const char* kRightStyle = R"(fill="#4f81bd" stroke="#1f3b5c" stroke-width="1" stroke-linejoin="round")";
constexpr const char* kFrontStyle = R"(fill="#3a6595" stroke="#1f3b5c" stroke-width="1" stroke-linejoin="round")";
constexpr const char* kTargetEdgeStyle = R"(stroke="#d62728" stroke-width="2" stroke-dasharray="4 3")";

// The three visible faces (+y, +x, +z) of every cube, farthest first (smaller x + y + z: cubes of equal
// sum never overlap in this projection), each cube's index on its top face; the target's cells as
// dashed silhouettes over them.
std::string isometric_picture(const Isometric& iso, const std::vector<graph::Cell>& cells,
                              const std::vector<graph::Cell>& outline, double font) {
  Svg part(0, 0);
  std::vector<int> order(cells.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return cells[a].x + cells[a].y + cells[a].z < cells[b].x + cells[b].y + cells[b].z;
  });
  auto face = [&](graph::Cell c, std::array<std::array<int, 3>, 4> corners, const char* style) {
    std::vector<std::pair<double, double>> points;
    for (const auto& k : corners) points.push_back(iso.at(c.x + k[0], c.y + k[1], c.z + k[2]));
    part.polygon(points, style);
  };
  const std::string index_style = R"(fill="#1f3b5c" font-family="sans-serif" font-weight="bold" font-size=")" +
                                  svg_number(font) + "\"";
  for (const int i : order) {
    const graph::Cell c = cells[i];
    face(c, {{{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}}}, kTopStyle);
    face(c, {{{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}}, kRightStyle);
    face(c, {{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}}, kFrontStyle);
    const auto [tx, ty] = iso.at(c.x + 0.5, c.y + 1, c.z + 0.5);
    part.text(tx, ty + font * 0.35, std::to_string(i), index_style);
  }
  for (const graph::Cell c : outline) {
    std::vector<std::pair<double, double>> hexagon;
    for (const auto& k : std::array<std::array<int, 3>, 7>{
             {{0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}})
      hexagon.push_back(iso.at(c.x + k[0], c.y + k[1], c.z + k[2]));
    part.polyline(hexagon, kTargetEdgeStyle);
  }
  return part.body();
}

std::string isometric_svg(const std::vector<std::vector<graph::Cell>>& frames, const std::vector<graph::Cell>& outline,
                          const std::vector<graph::Cell>& all, const RenderOptions& options) {
  const double cell = options.cell_pixels, title_height = options.title.empty() ? 0 : cell, margin = cell / 2;
  // Extent of the projected corners of every cell shown.
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  const Isometric unit{cell};
  for (const graph::Cell c : all)
    for (int k = 0; k < 8; ++k) {
      const auto [x, y] = unit.at(c.x + (k & 1), c.y + (k >> 1 & 1), c.z + (k >> 2 & 1));
      min_x = std::min(min_x, x), max_x = std::max(max_x, x), min_y = std::min(min_y, y), max_y = std::max(max_y, y);
    }
  const double title_font = cell * 0.45;
  const double width = std::max(max_x - min_x + 2 * margin, 0.6 * title_font * double(options.title.size()) + cell);
  const double height = max_y - min_y + 2 * margin + title_height;
  const Isometric iso{cell, (width - (max_x - min_x)) / 2 - min_x, title_height + margin - min_y};
  Svg svg(width, height);
  svg.rect(0, 0, width, height, R"(fill="white")");
  if (!options.title.empty())
    svg.text(width / 2, cell * 0.7, options.title, R"(font-family="sans-serif" font-size=")" + svg_number(title_font) + "\"");
  const double font = cell * 0.36;
  if (frames.size() == 1) {
    svg.raw("<g>" + isometric_picture(iso, frames[0], outline, font) + "</g>");
    return svg.str();
  }
  // One group per frame, visible during its share of the loop.
  const double total = options.seconds_per_frame * double(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::string values, times;
    for (std::size_t j = 0; j < frames.size(); ++j) {
      values += std::string(j ? ";" : "") + (j == k ? "inline" : "none");
      times += (j ? ";" : "") + svg_number(double(j) / frames.size());
    }
    svg.raw("<g display=\"" + std::string(k == 0 ? "inline" : "none") + "\"><animate attributeName=\"display\" values=\"" +
            values + "\" keyTimes=\"" + times + "\" dur=\"" + svg_number(total) +
            "s\" calcMode=\"discrete\" repeatCount=\"indefinite\"/>" +
            isometric_picture(iso, frames[k], k + 1 == frames.size() ? outline : std::vector<graph::Cell>{}, font) + "</g>");
  }
  return svg.str();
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
  const bool isometric = options.isometric || std::any_of(all.begin(), all.end(), [](graph::Cell c) { return c.z != 0; }) ||
                         (options.target && std::any_of(options.target->begin(), options.target->end(),
                                                        [](graph::Cell c) { return c.z != 0; }));
  const graph::Lattice& lattice = isometric ? graph::Lattice::cubic() : graph::Lattice::square();
  std::vector<graph::Cell> outline;
  if (options.target) {
    outline = placed_target(*options.target, frames.back(), lattice);
    all.insert(all.end(), outline.begin(), outline.end());
  }
  if (isometric) return isometric_svg(frames, outline, all, options);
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
