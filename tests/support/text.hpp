#pragma once
// Small text helpers for tests that inspect generated documents (SVG, JSON text).
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>

namespace cubeswarm::testing {

/// Number of (possibly overlapping) occurrences of `what` in `text`.
inline int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The whole content of a file ("" when it cannot be read).
inline std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace cubeswarm::testing
