#pragma once
// Line charts as standalone SVG: training curves and the study's figures.
#include <cmath>
#include <string>
#include <vector>

namespace cubeswarm::ppo {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::vector<double> low, high;  ///< optional band (e.g. quartiles), same length as x
  std::string colour;             ///< empty = from the palette
  bool markers = false;           ///< a dot at every point (series with few points)
  bool dashed = false;            ///< reference lines (e.g. a paper's reported value)
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool y_from_zero = false;
  double x_min = NAN, x_max = NAN;  ///< fixed x range (NaN: from the data)
  double y_top_at_least = NAN;      ///< the y axis reaches at least this (a rate's 1), NaN: the data's top
};

/// The k-th colour of the palette used for series without a colour of their own (cycling).
std::string palette_colour(std::size_t k);

/// Panels side by side in one SVG document; NaN points are skipped (gaps).
std::string line_charts_svg(const std::vector<Panel>& panels, const std::string& title);

}  // namespace cubeswarm::ppo
