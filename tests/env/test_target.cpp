#include "env/target.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "support/text.hpp"

namespace cubeswarm::env {
namespace {

using graph::Cell;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

std::string temp_file(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << content;
  return path;
}

TEST(Target, BuiltinsHaveThePaperSizesAndBudgets) {
  EXPECT_EQ(builtin_target("line").size(), 9);
  EXPECT_EQ(builtin_target("table").size(), 9);
  EXPECT_EQ(builtin_target("chair").size(), 9);
  EXPECT_EQ(builtin_target("sunshield").size(), 11);
  EXPECT_EQ(builtin_target("line").max_steps, 300);
  EXPECT_EQ(builtin_target("line").train_steps, 40000);
  EXPECT_EQ(builtin_target("chair").max_steps, 800);
  EXPECT_EQ(builtin_target("table").train_steps, 100000);
  EXPECT_EQ(builtin_target("sunshield").max_steps, 2000);
  EXPECT_EQ(builtin_target("sunshield").train_steps, 120000);
}

TEST(Target, ChairCellsWithRowZeroOnTop) {
  const Target chair = builtin_target("chair");
  std::vector<Cell> cells = chair.cells, expected = {{0, 4}, {0, 3}, {0, 2}, {1, 2}, {2, 2},
                                                      {0, 1}, {2, 1}, {0, 0}, {2, 0}};
  EXPECT_EQ(cells, expected);
}

TEST(Target, DataFilesEqualTheEmbeddedBuiltins) {
  for (const std::string& name : builtin_target_names()) {
    EXPECT_EQ(cubeswarm::testing::file_text(std::string(CUBESWARM_DATA_DIR) + "/targets/" + name + ".txt"),
              builtin_target_ascii(name))
        << name;
  }
}

TEST(Target, AsciiArtWithSpacesDotsAndCarriageReturns) {
  const Target t = parse_ascii_target("## \r\n.#\n\n", "hook", "test");
  EXPECT_EQ(t.cells, (std::vector<Cell>{{0, 1}, {1, 1}, {1, 0}}));
  EXPECT_EQ(t.max_steps, 300) << "100·N for small shapes";
  EXPECT_EQ(to_ascii(t.cells), "##\n.#\n");
}

TEST(Target, AsciiErrorsNameTheSourceLineAndColumn) {
  EXPECT_EQ(message_of([] { parse_ascii_target("##\n#x\n", "t", "f.txt"); }),
            "f.txt:2:2: unexpected character 'x' (use '#' for a cube, '.' or space for empty)");
  EXPECT_EQ(message_of([] { parse_ascii_target("...\n", "t", "f.txt"); }), "f.txt: no cubes ('#') in the target");
  EXPECT_NE(message_of([] { parse_ascii_target("##.\n..#\n", "t", "f.txt"); }).find("f.txt:2:3: cube not face-connected"),
            std::string::npos);
}

TEST(Target, JsonShapesAreNormalisedAndValidated) {
  const Target t = parse_json_target(R"({"cells": [[5, 5], [6, 5], [6, 6]]})", "j", "j.json");
  EXPECT_EQ(t.cells, (std::vector<Cell>{{0, 0}, {1, 0}, {1, 1}}));
  EXPECT_NE(message_of([] { parse_json_target("{", "j", "j.json"); }).find("j.json: not valid JSON"), std::string::npos);
  EXPECT_NE(message_of([] { parse_json_target(R"({"cells": [[0, 0], [0, "a"]]})", "j", "j.json"); }).find("cells[1]"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_json_target(R"({"cells": []})", "j", "j.json"); }).find("empty"), std::string::npos);
  EXPECT_NE(message_of([] { parse_json_target(R"({"cells": [[0, 0], [2, 0]]})", "j", "j.json"); }).find("disconnected"),
            std::string::npos);
  EXPECT_NE(message_of([] { parse_json_target(R"({"cell": []})", "j", "j.json"); }).find("expected"), std::string::npos);
}

// Integers beyond int64 used to wrap (2^63 and above) or overflow std::abs (-2^63) into accepted
// coordinates, read as another cell (tests/fuzz/regressions/target_file).
TEST(Target, JsonCoordinatesOutOfRangeAreRefusedWhateverTheirSize) {
  for (const char* x : {"1048577", "-1048577", "9223372036854775807", "-9223372036854775808", "9223372036854775808",
                        "18446744073709551615"})
    EXPECT_NE(message_of([x] { parse_json_target(std::string(R"({"cells": [[)") + x + R"(, 0], [1, 0]]})", "j", "j.json"); })
                  .find("out of range"),
              std::string::npos)
        << x;
  EXPECT_EQ(parse_json_target(R"({"cells": [[1048576, 0], [1048575, 0], [1048574, 0]]})", "j", "j.json").size(), 3);
  // Beyond double, nlohmann's parser throws out_of_range, not parse_error (it used to escape).
  EXPECT_NE(message_of([] { parse_json_target(R"({"cells": [[18446e44073709551615, 0]]})", "j", "j.json"); })
                .find("j.json: not valid JSON"),
            std::string::npos);
}

TEST(Target, ResolvesNamesAndFiles) {
  EXPECT_EQ(resolve_target("table").cells, builtin_target("table").cells);
  const Target ascii = resolve_target(temp_file("elbow.txt", "#.\n##\n"));
  EXPECT_EQ(ascii.name, "elbow");
  EXPECT_EQ(ascii.size(), 3);
  const Target json = resolve_target(temp_file("pair.json", R"({"cells": [[0, 0], [0, 1]]})"));
  EXPECT_EQ(json.name, "pair");
  EXPECT_EQ(json.size(), 2);
  EXPECT_NE(message_of([] { resolve_target("no-such-target"); }).find("neither a built-in (line, table, chair, sunshield)"),
            std::string::npos);
}

TEST(Target, GeneratedShapesOfAnySize) {
  const Target line = resolve_target("line:100");
  EXPECT_EQ(line.name, "line:100");
  ASSERT_EQ(line.size(), 100);
  EXPECT_EQ(line.cells[99], (Cell{99, 0}));
  EXPECT_EQ(line.max_steps, 4 * 100 * 100) << "4·N·D for long shapes";
  EXPECT_EQ(resolve_target("line:9").cells, builtin_target("line").cells);
  const Target rect = resolve_target("rect:3x2");
  EXPECT_EQ(rect.cells, (std::vector<Cell>{{0, 1}, {1, 1}, {2, 1}, {0, 0}, {1, 0}, {2, 0}}));
  EXPECT_EQ(rect.max_steps, 600);
  EXPECT_EQ(resolve_target("rect:10x10").max_steps, 10000);
}

TEST(Target, ScaledShapesAreBlocksOfTheOriginal) {
  const Target table2 = resolve_target("table*2");
  EXPECT_EQ(table2.name, "table*2");
  EXPECT_EQ(table2.size(), 36);
  EXPECT_EQ(to_ascii(table2.cells), "##########\n##########\n##......##\n##......##\n##......##\n##......##\n");
  EXPECT_EQ(resolve_target("sunshield*3").size(), 99);
  std::vector<Cell> scaled = resolve_target("rect:3x1*2").cells, block = resolve_target("rect:6x2").cells;
  std::sort(scaled.begin(), scaled.end());
  std::sort(block.begin(), block.end());
  EXPECT_EQ(scaled, block) << "any spec scales";
  EXPECT_EQ(resolve_target("line*1").cells, builtin_target("line").cells);
}

TEST(Target, GeneratedSpecErrorsSayWhatIsExpected) {
  EXPECT_NE(message_of([] { resolve_target("line:2"); }).find("3 <= N"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("line:x"); }).find("expected line:N"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("line:9-25"); }).find("range of sizes"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("line:99999999999"); }).find("expected line:N"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("rect:3"); }).find("expected rect:WxH"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("rect:1x2"); }).find("3 <= W·H"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("table*0"); }).find("k >= 1"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("table*"); }).find("expected SHAPE*k"), std::string::npos);
  EXPECT_NE(message_of([] { resolve_target("nothing*2"); }).find("unknown target 'nothing'"), std::string::npos);
}

}  // namespace
}  // namespace cubeswarm::env
