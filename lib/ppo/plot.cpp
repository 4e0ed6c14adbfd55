#include "ppo/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "env/svg.hpp"

namespace cubeswarm::ppo {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 300, kLeft = 62, kRight = 14, kTop = 34, kBottom = 46;
const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf", "#e377c2", "#bcbd22"};

std::string tick_label(double v) {
  char buf[32];
  // Whole numbers as written (40000, not 4e+04); small fractions in exponent form.
  if (std::fabs(v) >= 1 && std::fabs(v) < 1e9 && v == std::round(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, std::fabs(v) < 0.01 && v != 0 ? "%.3g" : "%.4g", v);
  return buf;
}

// Round tick spacing: 1, 2 or 5 times a power of ten, about five ticks over [lo, hi].
double tick_step(double lo, double hi) {
  const double raw = (hi - lo) / 5, p = std::pow(10, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

void range_of(const Panel& panel, bool x_axis, double& lo, double& hi) {
  lo = INFINITY, hi = -INFINITY;
  for (const Series& s : panel.series)
    for (const std::vector<double>* values : {&s.x, &s.y, &s.low, &s.high}) {
      if ((values == &s.x) != x_axis) continue;
      for (double v : *values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (!x_axis && panel.y_from_zero) lo = std::min(lo, 0.0);
  if (!x_axis && std::isfinite(panel.y_top_at_least)) hi = std::max(hi, panel.y_top_at_least);
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  // Dots must not sit on the frame: a margin around data drawn with markers.
  const bool markers = std::any_of(panel.series.begin(), panel.series.end(), [](const Series& s) { return s.markers; });
  if (markers) {
    const double pad = 0.06 * (hi - lo);
    hi += pad;
    if (!(!x_axis && panel.y_from_zero && lo == 0)) lo -= pad;
  }
  if (x_axis && std::isfinite(panel.x_min)) lo = panel.x_min;
  if (x_axis && std::isfinite(panel.x_max)) hi = panel.x_max;
}

void draw_panel(env::Svg& svg, const Panel& panel, double ox) {
  double x0, x1, y0, y1;
  range_of(panel, true, x0, x1);
  range_of(panel, false, y0, y1);
  const double w = kPanelWidth - kLeft - kRight, h = kPanelHeight - kTop - kBottom;
  auto px = [&](double x) { return ox + kLeft + (x - x0) / (x1 - x0) * w; };
  auto py = [&](double y) { return kTop + h - (y - y0) / (y1 - y0) * h; };
  svg.text(ox + kPanelWidth / 2, 20, panel.title, R"(font-size="14")");
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = axis ? y0 : x0, hi = axis ? y1 : x1, step = tick_step(lo, hi);
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
      if (axis == 0) {
        svg.line(px(t), kTop, px(t), kTop + h, R"(stroke="#ddd")");
        svg.text(px(t), kTop + h + 16, tick_label(t), R"(font-size="11")");
      } else {
        svg.line(ox + kLeft, py(t), ox + kLeft + w, py(t), R"(stroke="#ddd")");
        svg.text(ox + kLeft - 5, py(t) + 4, tick_label(t), R"(font-size="11" text-anchor="end")");
      }
    }
  }
  svg.rect(ox + kLeft, kTop, w, h, R"(fill="none" stroke="#444")");
  svg.text(ox + kLeft + w / 2, kPanelHeight - 8, panel.x_label, R"(font-size="12")");
  svg.text(ox + 14, kTop + h / 2, panel.y_label,
           "font-size=\"12\" transform=\"rotate(-90 " + env::svg_number(ox + 14) + " " + env::svg_number(kTop + h / 2) + ")\"");
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    const Series& s = panel.series[k];
    const std::string colour = s.colour.empty() ? palette_colour(k) : s.colour;
    if (s.low.size() == s.x.size() && s.high.size() == s.x.size() && !s.x.empty()) {
      std::string points;
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.low[i])) points += env::svg_number(px(s.x[i])) + "," + env::svg_number(py(s.high[i])) + " ";
      for (std::size_t i = s.x.size(); i-- > 0;)
        if (std::isfinite(s.low[i])) points += env::svg_number(px(s.x[i])) + "," + env::svg_number(py(s.low[i])) + " ";
      svg.raw("<polygon points=\"" + points + "\" fill=\"" + colour + "\" fill-opacity=\"0.18\" stroke=\"none\"/>");
    }
    // One polyline per run of finite points: NaN leaves a gap.
    std::vector<std::pair<double, double>> run;
    auto flush = [&] {
      if (!run.empty())
        svg.polyline(run, "stroke=\"" + colour + "\" stroke-width=\"1.8\"" + (s.dashed ? " stroke-dasharray=\"5 4\"" : ""));
      run.clear();
    };
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (std::isfinite(s.y[i])) run.emplace_back(px(s.x[i]), py(s.y[i]));
      else flush();
    }
    flush();
    if (s.markers)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        svg.circle(px(s.x[i]), py(s.y[i]), 3.2, "fill=\"" + colour + "\"");
        // A band is a whisker here: at isolated points a polygon would not show.
        if (s.low.size() == s.x.size() && s.high.size() == s.x.size() && std::isfinite(s.low[i]))
          svg.line(px(s.x[i]), py(s.low[i]), px(s.x[i]), py(s.high[i]), "stroke=\"" + colour + "\" stroke-width=\"1.2\"");
      }
    if (!s.label.empty())
      svg.text(ox + kLeft + 8, kTop + 16 + 15 * double(k), s.label,  // a white halo keeps it readable over lines
               "font-size=\"11\" text-anchor=\"start\" fill=\"" + colour +
                   "\" stroke=\"white\" stroke-width=\"3\" paint-order=\"stroke\"");
  }
}

}  // namespace

std::string palette_colour(std::size_t k) { return kPalette[k % std::size(kPalette)]; }

std::string line_charts_svg(const std::vector<Panel>& panels, const std::string& title) {
  const double width = kPanelWidth * double(std::max<std::size_t>(1, panels.size())), height = kPanelHeight + 26;
  env::Svg svg(width, height);
  svg.rect(0, 0, width, height, R"(fill="white")");
  svg.text(8, height - 6, title, R"(font-size="11" text-anchor="start" fill="#666")");
  for (std::size_t p = 0; p < panels.size(); ++p) draw_panel(svg, panels[p], kPanelWidth * double(p));
  return svg.str();
}

}  // namespace cubeswarm::ppo
