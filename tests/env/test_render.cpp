#include "env/render.hpp"

#include <gtest/gtest.h>

#include "support/text.hpp"

#include "env/target.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

using cubeswarm::testing::occurrences;

TEST(Render, StaticPictureShowsEveryCubeWithItsIndex) {
  const std::vector<Cell> cells = builtin_target("chair").cells;
  const std::string svg = render_svg(cells);
  EXPECT_EQ(occurrences(svg, "<rect"), 1 + 9);  // background + cubes
  for (int i = 0; i < 9; ++i) EXPECT_NE(svg.find(">" + std::to_string(i) + "</text>"), std::string::npos) << i;
  EXPECT_EQ(occurrences(svg, "<animate"), 0);
}

TEST(Render, TargetOutlineFollowsTheBestPlacement) {
  RenderOptions options;
  options.target = builtin_target("line").cells;
  std::vector<Cell> vertical;
  for (int y = 0; y < 9; ++y) vertical.push_back({0, y});
  const std::string svg = render_svg(vertical, options);
  EXPECT_EQ(occurrences(svg, "<line"), 2 * 9 + 2);  // the perimeter of a 1×9 strip, cell side by side
  // Placed on the vertical line, the picture stays one cell wide: 36 px cells plus 18 px margins.
  EXPECT_NE(svg.find(R"(width="72")"), std::string::npos);
}

TEST(Render, AnimationHasOneDiscreteStepPerFrame) {
  const std::vector<std::vector<Cell>> frames = {{{0, 0}, {1, 0}}, {{0, 0}, {1, -1}}, {{0, 0}, {0, -1}}};
  const std::string svg = render_animation_svg(frames);
  EXPECT_EQ(occurrences(svg, "<animate"), 2 * 2 * 2);  // x and y of the rectangle and the label, per cube
  EXPECT_EQ(occurrences(svg, R"(keyTimes="0;0.333333;0.666667")"), 8);
  EXPECT_EQ(occurrences(svg, R"(calcMode="discrete")"), 8);
  EXPECT_THROW(render_animation_svg({{{0, 0}}, {{0, 0}, {1, 0}}}), std::invalid_argument);
  EXPECT_THROW(render_animation_svg({}), std::invalid_argument);
}

}  // namespace
}  // namespace cubeswarm::env
