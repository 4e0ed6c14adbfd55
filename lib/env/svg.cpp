#include "env/svg.hpp"

#include <cmath>
#include <cstdio>

namespace cubeswarm::env {

std::string escape_xml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svg_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 1e-9 ? 0.0 : v);
  return buf;
}

Svg::Svg(double width, double height) : width_(width), height_(height) {}

Svg& Svg::rect(double x, double y, double w, double h, const std::string& attributes) {
  body_ += "<rect x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\" width=\"" + svg_number(w) +
           "\" height=\"" + svg_number(h) + "\" " + attributes + "/>\n";
  return *this;
}

Svg& Svg::line(double x1, double y1, double x2, double y2, const std::string& attributes) {
  body_ += "<line x1=\"" + svg_number(x1) + "\" y1=\"" + svg_number(y1) + "\" x2=\"" + svg_number(x2) + "\" y2=\"" +
           svg_number(y2) + "\" " + attributes + "/>\n";
  return *this;
}

namespace {

std::string points_text(const std::vector<std::pair<double, double>>& points) {
  std::string list;
  for (const auto& [x, y] : points) list += (list.empty() ? "" : " ") + svg_number(x) + "," + svg_number(y);
  return list;
}

}  // namespace

Svg& Svg::polyline(const std::vector<std::pair<double, double>>& points, const std::string& attributes) {
  body_ += "<polyline points=\"" + points_text(points) + "\" fill=\"none\" " + attributes + "/>\n";
  return *this;
}

Svg& Svg::polygon(const std::vector<std::pair<double, double>>& points, const std::string& attributes) {
  body_ += "<polygon points=\"" + points_text(points) + "\" " + attributes + "/>\n";
  return *this;
}

Svg& Svg::text(double x, double y, const std::string& text, const std::string& attributes) {
  const bool anchored = attributes.find("text-anchor") != std::string::npos;
  body_ += "<text x=\"" + svg_number(x) + "\" y=\"" + svg_number(y) + "\"" +
           (anchored ? "" : " text-anchor=\"middle\"") + " " + attributes + ">" + escape_xml(text) + "</text>\n";
  return *this;
}

Svg& Svg::raw(const std::string& element) {
  body_ += element + "\n";
  return *this;
}

std::string Svg::str() const {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         svg_number(width_) + "\" height=\"" + svg_number(height_) + "\" viewBox=\"0 0 " + svg_number(width_) + " " +
         svg_number(height_) + "\">\n" + body_ + "</svg>\n";
}

}  // namespace cubeswarm::env
