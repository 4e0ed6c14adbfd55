#include "ppo/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace cubeswarm::ppo {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 300, kLeft = 62, kRight = 14, kTop = 34, kBottom = 46;
const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf"};

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string number(double v) {
  char buf[32];
  if (std::fabs(v) >= 10000 || (std::fabs(v) < 0.01 && v != 0)) std::snprintf(buf, sizeof buf, "%.3g", v);
  else std::snprintf(buf, sizeof buf, "%.4g", v);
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
  for (const Series& s : panel.series) {
    for (const auto* values : x_axis ? std::vector<const std::vector<double>*>{&s.x}
                                     : std::vector<const std::vector<double>*>{&s.y, &s.low, &s.high})
      for (double v : *values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (!x_axis && panel.y_from_zero) lo = std::min(lo, 0.0);
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
}

void draw_panel(std::ostringstream& os, const Panel& panel, double ox) {
  double x0, x1, y0, y1;
  range_of(panel, true, x0, x1);
  range_of(panel, false, y0, y1);
  const double w = kPanelWidth - kLeft - kRight, h = kPanelHeight - kTop - kBottom;
  auto px = [&](double x) { return ox + kLeft + (x - x0) / (x1 - x0) * w; };
  auto py = [&](double y) { return kTop + h - (y - y0) / (y1 - y0) * h; };
  os << "<text x='" << ox + kPanelWidth / 2 << "' y='20' text-anchor='middle' font-size='14'>" << escape(panel.title)
     << "</text>\n";
  os << "<rect x='" << ox + kLeft << "' y='" << kTop << "' width='" << w << "' height='" << h
     << "' fill='none' stroke='#444'/>\n";
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = axis ? y0 : x0, hi = axis ? y1 : x1, step = tick_step(lo, hi);
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
      if (axis == 0)
        os << "<line x1='" << px(t) << "' y1='" << kTop << "' x2='" << px(t) << "' y2='" << kTop + h
           << "' stroke='#ddd'/><text x='" << px(t) << "' y='" << kTop + h + 16
           << "' text-anchor='middle' font-size='11'>" << number(t) << "</text>\n";
      else
        os << "<line x1='" << ox + kLeft << "' y1='" << py(t) << "' x2='" << ox + kLeft + w << "' y2='" << py(t)
           << "' stroke='#ddd'/><text x='" << ox + kLeft - 5 << "' y='" << py(t) + 4
           << "' text-anchor='end' font-size='11'>" << number(t) << "</text>\n";
    }
  }
  os << "<text x='" << ox + kLeft + w / 2 << "' y='" << kPanelHeight - 8 << "' text-anchor='middle' font-size='12'>"
     << escape(panel.x_label) << "</text>\n";
  os << "<text transform='translate(" << ox + 14 << "," << kTop + h / 2
     << ") rotate(-90)' text-anchor='middle' font-size='12'>" << escape(panel.y_label) << "</text>\n";
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    const Series& s = panel.series[k];
    const std::string colour = s.colour.empty() ? kPalette[k % std::size(kPalette)] : s.colour;
    if (s.low.size() == s.x.size() && s.high.size() == s.x.size() && !s.x.empty()) {
      os << "<polygon fill='" << colour << "' fill-opacity='0.18' stroke='none' points='";
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.low[i])) os << px(s.x[i]) << "," << py(s.high[i]) << " ";
      for (std::size_t i = s.x.size(); i-- > 0;)
        if (std::isfinite(s.low[i])) os << px(s.x[i]) << "," << py(s.low[i]) << " ";
      os << "'/>\n";
    }
    os << "<path fill='none' stroke='" << colour << "' stroke-width='1.8' d='";
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      os << (pen_down ? "L" : "M") << px(s.x[i]) << "," << py(s.y[i]) << " ";
      pen_down = true;
    }
    os << "'/>\n";
    if (!s.label.empty())
      os << "<text x='" << ox + kLeft + 8 << "' y='" << kTop + 16 + 15 * k << "' font-size='11' fill='" << colour
         << "'>" << escape(s.label) << "</text>\n";
  }
}

}  // namespace

std::string line_charts_svg(const std::vector<Panel>& panels, const std::string& title) {
  std::ostringstream os;
  const double width = kPanelWidth * std::max<std::size_t>(1, panels.size()), height = kPanelHeight + 26;
  os << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height << "' viewBox='0 0 "
     << width << " " << height << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  os << "<text x='8' y='" << height - 6 << "' font-size='11' fill='#666'>" << escape(title) << "</text>\n";
  for (std::size_t p = 0; p < panels.size(); ++p) draw_panel(os, panels[p], kPanelWidth * double(p));
  os << "</svg>\n";
  return os.str();
}

}  // namespace cubeswarm::ppo
