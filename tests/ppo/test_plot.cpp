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

TEST(LineCharts, MarkersWithWhiskersAndDashedReferences) {
  Series points{"points", {1, 2}, {0.5, 0.8}, {0.4, 0.7}, {0.6, 0.9}, "", true};
  Series reference{"m", {1, 2}, {1, 2}, {}, {}, "#aaa", false, true};
  const std::string svg = line_charts_svg({{"p", "x", "y", {points, reference}, true}}, "t");
  EXPECT_EQ(occurrences(svg, "<circle"), 2);             // one dot per point
  EXPECT_EQ(occurrences(svg, "stroke-dasharray"), 1);    // only the reference is dashed
  EXPECT_EQ(occurrences(svg, "stroke-width=\"1.2\""), 2); // a whisker per point for the band
}

TEST(LineCharts, ARatesAxisReachesOneWhateverTheData) {
  Panel rate{"r", "x", "success", {Series{"s", {2, 3}, {0, 0.3}, {}, {}, ""}}, true};
  EXPECT_EQ(line_charts_svg({rate}, "t").find(">1<"), std::string::npos);  // ticks stop near 0.3
  rate.y_top_at_least = 1;
  EXPECT_NE(line_charts_svg({rate}, "t").find(">1<"), std::string::npos);
}

}  // namespace
}  // namespace cubeswarm::ppo
