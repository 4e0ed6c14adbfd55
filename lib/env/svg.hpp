#pragma once
// A minimal SVG writer: elements appended in drawing order, coordinates in pixels with y downwards.
// Generic: knows nothing about cubes (env/render.hpp draws them).
#include <string>
#include <utility>
#include <vector>

namespace cubeswarm::env {

/// Escapes &, <, >, " for XML text and attribute values.
std::string escape_xml(const std::string& text);

class Svg {
 public:
  Svg(double width, double height);

  /// `attributes` are extra raw attributes, e.g. R"(fill="#4f81bd" stroke="black")".
  Svg& rect(double x, double y, double w, double h, const std::string& attributes);
  Svg& line(double x1, double y1, double x2, double y2, const std::string& attributes);
  Svg& polyline(const std::vector<std::pair<double, double>>& points, const std::string& attributes);
  /// A closed, filled shape (`attributes` set its fill).
  Svg& polygon(const std::vector<std::pair<double, double>>& points, const std::string& attributes);
  /// Text is escaped; anchored at its middle unless `attributes` say otherwise.
  Svg& text(double x, double y, const std::string& text, const std::string& attributes);
  /// An element written as given (e.g. one with SMIL <animate> children); must be well-formed.
  Svg& raw(const std::string& element);

  double width() const { return width_; }
  double height() const { return height_; }
  /// The complete document, and its elements alone (to nest them in a group).
  std::string str() const;
  const std::string& body() const { return body_; }

 private:
  double width_, height_;
  std::string body_;
};

/// Number formatting for SVG attributes: shortest round-trip-ish text, no exponent for usual sizes.
std::string svg_number(double v);

}  // namespace cubeswarm::env
