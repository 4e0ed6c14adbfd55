#include "env/svg.hpp"

#include <gtest/gtest.h>

#include "support/text.hpp"

namespace cubeswarm::env {
namespace {

using cubeswarm::testing::occurrences;

TEST(Svg, EscapesAndWritesElementsInOrder) {
  EXPECT_EQ(escape_xml("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  Svg svg(100, 50);
  svg.rect(1, 2, 3, 4, R"(fill="red")").line(0, 0, 10, 10, R"(stroke="black")").text(5, 5, "x<y", "");
  svg.polyline({{0, 0}, {1.5, 2}}, R"(stroke="blue")").polygon({{0, 0}, {2, 0}, {1, 1}}, R"(fill="green")");
  const std::string s = svg.str();
  EXPECT_EQ(s.rfind("<?xml", 0), 0u);
  EXPECT_NE(s.find(R"(viewBox="0 0 100 50")"), std::string::npos);
  EXPECT_NE(s.find(R"(<rect x="1" y="2" width="3" height="4" fill="red"/>)"), std::string::npos);
  EXPECT_NE(s.find(R"(points="0,0 1.5,2")"), std::string::npos);
  EXPECT_NE(s.find(R"(<polygon points="0,0 2,0 1,1" fill="green"/>)"), std::string::npos);
  EXPECT_NE(s.find(">x&lt;y</text>"), std::string::npos);
  EXPECT_LT(s.find("<rect"), s.find("<line"));
  EXPECT_EQ(s.substr(s.size() - 7), "</svg>\n");
  EXPECT_EQ(occurrences(s, "<"), occurrences(s, ">"));
}

}  // namespace
}  // namespace cubeswarm::env
