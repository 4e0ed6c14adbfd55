#include "ppo/plot.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "support/text.hpp"

namespace cubeswarm::ppo {
namespace {

using cubeswarm::testing::occurrences;

TEST(LineCharts, OnePathPerSeriesAndGapsAtNaN) {
  Series a{"a & b", {0, 1, 2, 3}, {1, NAN, 2, 3}, {}, {}, ""};
  Series b{"band", {0, 1}, {0, 1}, {0, 0.5}, {0.5, 2}, "#000000"};
  const std::string svg = line_charts_svg({{"left", "x", "y", {a}, false}, {"right", "x", "y", {b}, true}}, "t");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  // Series a: the NaN splits it into two polylines; series b is one, plus its band.
  EXPECT_EQ(occurrences(svg, "<polyline"), 3);
  EXPECT_EQ(occurrences(svg, "<polygon"), 1);
  EXPECT_NE(svg.find("a &amp; b"), std::string::npos);
}

}  // namespace
}  // namespace cubeswarm::ppo
