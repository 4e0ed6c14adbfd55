#pragma once
// Small text helpers for tests that inspect generated documents (SVG, JSON text).
#include <cstddef>
#include <string>

namespace cubeswarm::testing {

/// Number of (possibly overlapping) occurrences of `what` in `text`.
inline int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace cubeswarm::testing
