// The environment subcommands run as a user runs them: build/bin/cubeswarm through popen.
#include <algorithm>
#include <fstream>
#include <string>

#include "support/cli_runner.hpp"

namespace {
using namespace cubeswarm::testing;

std::string error_of(const nlohmann::json& reply) { return reply.value("error", std::string("(no error)")); }

const std::string kLine = R"({"cells": [[0,0],[1,0],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0],[8,0]]})";
const std::string kBentLine = R"({"cells": [[0,0],[1,0],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0],[7,1]]})";

TEST(CliLegal, ListsMovesSortedWithDestinations) {
  const Result r = run("legal", R"({"cells": [[0, 0], [1, 0], [2, 0]]})" "\n");
  ASSERT_EQ(r.status, 0);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["moves"], nlohmann::json::parse("[[0,0,1,-1],[0,1,1,1],[2,0,1,1],[2,1,1,-1]]"));
}

TEST(CliLegal, SlidingSquaresAnswerWithTheirEightActions) {
  // A row of three: each end turns around its neighbour's corner, NE (4) or SE (7) from the left end.
  const Result r = run("legal --swarm slide2d", R"({"cells": [[0, 0], [1, 0], [2, 0]]})" "\n");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(r.lines()[0]["moves"], nlohmann::json::parse("[[0,4,1,1],[0,7,1,-1],[2,5,1,1],[2,6,1,-1]]"));
  EXPECT_EQ(run("legal --swarm hexagons", "").status, 2);
  EXPECT_NE(stderr_text().find("slide2d"), std::string::npos) << stderr_text();
}

TEST(CliLegal, Pivot3dAnswersWithEsasSixActionsAndTheirDestinations) {
  // docs/pivot3d-rules.md T1–T5: two cubes along y; cube 0 turns in x-y (0, 1) and y-z (2, 3), and the
  // x-z plane (4, 5) never sees its neighbour. Cube 1 does the same on the other side.
  const Result r = run("legal --swarm pivot3d", R"({"cells": [[0, 0, 0], [0, 1, 0]]})" "\n");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(r.lines()[0]["moves"],
            nlohmann::json::parse("[[0,0,1,1,0],[0,1,-1,1,0],[0,2,0,1,-1],[0,3,0,1,1],"
                                  "[1,0,-1,0,0],[1,1,1,0,0],[1,2,0,0,1],[1,3,0,0,-1]]"));
  // Cells are triples for pivot3d and pairs otherwise; the error says which.
  EXPECT_EQ(run("legal --swarm pivot3d", R"({"cells": [[0, 0], [0, 1]]})" "\n").status, 2);
  const Result pairs = run("legal --swarm pivot3d", R"({"cells": [[0, 0], [0, 1]]})" "\n");
  EXPECT_NE(error_of(pairs.lines()[0]).find("[x, y, z]"), std::string::npos) << pairs.out;
}

TEST(CliLegal, LocalRadiusIsStricter) {
  // The middle of the bottom side of a 5×5 ring can move under the global check but not within radius 1.
  std::string ring = R"({"cells": [)";
  bool first = true;
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 5; ++y)
      if (x == 0 || y == 0 || x == 4 || y == 4) {
        ring += (first ? "" : ",") + std::string("[") + std::to_string(x) + "," + std::to_string(y) + "]";
        first = false;
      }
  ring += "]}\n";
  const auto global = run("legal", ring).lines()[0]["moves"];
  const auto local = run("legal --radius 1", ring).lines()[0]["moves"];
  EXPECT_LT(local.size(), global.size());
  for (const auto& m : local) EXPECT_NE(std::find(global.begin(), global.end(), m), global.end());
}

// Radius 0 sees no neighbour: only the ends of a line may move (it used to overflow a buffer).
TEST(CliLegal, RadiusZeroMovesOnlyLeaves) {
  const Result r = run("legal --radius 0", R"({"cells": [[0, 0], [1, 0], [2, 0]]})" "\n");
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.lines().at(0)["moves"], nlohmann::json::parse("[[0,0,1,-1],[0,1,1,1],[2,0,1,1],[2,1,1,-1]]"));
}

// Every bad-input case of the contract, each answered in place, the good lines after it still answered.
TEST(CliLegal, BadLinesAreAnsweredWithErrorsAndLaterLinesStillAnswered) {
  const std::string input = std::string("not json\n") + R"({"cell": [[0,0]]})" "\n" +
                            R"({"cells": [[0,0],[1,"a"]]})" "\n" + R"({"cells": [[0,0],[1,0.5]]})" "\n" +
                            R"({"cells": [[0,0],[1,99999999999]]})" "\n" + R"({"cells": [[0,0],[0,0]]})" "\n" +
                            R"({"cells": []})" "\n" + R"({"cells": [[0,0],[2,0]]})" "\n" + R"({"cells": [[0,0],[1,0]]})" "\n";
  const Result r = run("legal", input);
  EXPECT_EQ(r.status, 2);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 9u);
  EXPECT_NE(error_of(lines[0]).find("line 1: not valid JSON"), std::string::npos) << lines[0];
  EXPECT_NE(error_of(lines[1]).find("line 2: missing key \"cells\""), std::string::npos) << lines[1];
  EXPECT_NE(error_of(lines[2]).find("line 3: cells[1][1] must be an integer"), std::string::npos) << lines[2];
  EXPECT_NE(error_of(lines[3]).find("line 4: cells[1][1] must be an integer"), std::string::npos) << lines[3];
  EXPECT_NE(error_of(lines[4]).find("line 5: cells[1][1] = 99999999999 is out of range"), std::string::npos) << lines[4];
  EXPECT_NE(error_of(lines[5]).find("line 6: duplicate cell (0, 0) at indices 0 and 1"), std::string::npos) << lines[5];
  EXPECT_NE(error_of(lines[6]).find("line 7: empty ensemble"), std::string::npos) << lines[6];
  EXPECT_NE(error_of(lines[7]).find("line 8: disconnected ensemble"), std::string::npos) << lines[7];
  EXPECT_TRUE(lines[8].contains("moves")) << lines[8];
}

// Every byte sequence gets its error line and the batch goes on, in every JSON-lines subcommand here
// (policy: test_cli_gnn; cube_controller: test_cli_ppo).
TEST(CliJsonLines, EveryLineGetsAnAnswerWhateverItsBytes) {
  const std::string input = hostile_json_lines(R"({"cells": [[0,0],[1,0],[2,0]]})");
  for (const std::string command : {"legal", "overlap --target line:3", "optimal --target line:3", "bound --target line:3",
                                    "plan --target line:3"})
    expect_every_line_answered(run(command, input), command);
}

TEST(CliLegal, UsageErrors) {
  EXPECT_EQ(run("legal --radius x").status, 2);
  EXPECT_EQ(run("legal --radius -1").status, 2);
  EXPECT_EQ(run("legal --bogus").status, 2);
  const Result help = run("legal --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--radius"), std::string::npos);
}

TEST(CliOverlap, AnswersAndRejectsWrongShapes) {
  const Result r = run("overlap --target line", kLine + "\n" + kBentLine + "\n" + R"({"cells": [[0,0],[1,0]]})" "\n" +
                                                    kLine + "\n");
  EXPECT_EQ(r.status, 2);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], nlohmann::json::parse(R"({"overlap": 9})"));
  EXPECT_EQ(lines[1], nlohmann::json::parse(R"({"overlap": 8})"));
  EXPECT_NE(error_of(lines[2]).find("line 3: wrong shape: 2 cubes, but target 'line' has 9"), std::string::npos);
  EXPECT_EQ(lines[3], nlohmann::json::parse(R"({"overlap": 9})"));
  EXPECT_EQ(run("overlap --target line", kLine + "\n").status, 0);
}

TEST(CliOverlap, TargetsFromFilesAndBadTargets) {
  const std::string ascii = temp_path("elbow.txt");
  std::ofstream(ascii) << "#.\n##\n";
  const Result r = run("overlap --target " + ascii, R"({"cells": [[0,0],[1,0],[2,0]]})" "\n");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.lines()[0], nlohmann::json::parse(R"({"overlap": 2})"));
  const std::string bad = temp_path("bad.txt");
  std::ofstream(bad) << "#.\n.#\n";
  EXPECT_EQ(run("overlap --target " + bad, "").status, 2);
  EXPECT_NE(stderr_text().find("bad.txt:2:2: cube not face-connected"), std::string::npos) << stderr_text();
  EXPECT_EQ(run("overlap --target nosuchthing", "").status, 2);
  EXPECT_NE(stderr_text().find("unknown target 'nosuchthing'"), std::string::npos);
  EXPECT_EQ(run("overlap", "").status, 2);  // --target is required
}

TEST(CliOptimal, SlidingSquaresHaveTheirOwnOptimum) {
  // The bent line is one convex transition from the line (its last square turns around (7, 0)'s corner).
  // A JSON target that records its swarm refuses another.
  const Result r = run("optimal --target line --swarm slide2d", kBentLine + "\n");
  ASSERT_EQ(r.status, 0) << stderr_text();
  EXPECT_EQ(r.lines()[0]["moves"], 1);
  const std::string json_target = ::testing::TempDir() + "cubeswarm_slide_target.json";
  std::ofstream(json_target) << R"({"cells": [[0,0],[1,0],[2,0]], "swarm": "slide2d"})";
  EXPECT_EQ(run("optimal --target " + json_target, "").status, 2);  // recorded for slide2d, asked for pivot2d
  EXPECT_NE(stderr_text().find("--swarm slide2d"), std::string::npos) << stderr_text();
}

TEST(CliOptimal, DistancesAndUnreachable) {
  const std::string moved_twice = R"({"cells": [[1,1],[1,0],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0],[7,1]]})";
  const Result r = run("optimal --target line", kLine + "\n" + kBentLine + "\n" + moved_twice + "\n" + "[1]\n");
  EXPECT_EQ(r.status, 2);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], nlohmann::json::parse(R"({"moves": 0})"));
  EXPECT_EQ(lines[1], nlohmann::json::parse(R"({"moves": 1})"));
  EXPECT_EQ(lines[2], nlohmann::json::parse(R"({"moves": 2})"));
  EXPECT_NE(error_of(lines[3]).find("line 4:"), std::string::npos);
  EXPECT_NE(stderr_text().find("9910 configurations"), std::string::npos);
  const std::string big = temp_path("big.txt");
  std::ofstream(big) << "############\n";
  EXPECT_EQ(run("optimal --target " + big, "").status, 2);
  EXPECT_NE(stderr_text().find("at most 11"), std::string::npos);
}

TEST(CliRender, PictureAnimationAndNoHalfWrittenFile) {
  const std::string svg = temp_path("render.svg");
  std::remove(svg.c_str());
  EXPECT_EQ(run("render --out " + svg + " --target line", kBentLine + "\n").status, 0);
  const std::string picture = file_text(svg);
  EXPECT_NE(picture.find("</svg>"), std::string::npos);
  EXPECT_EQ(picture.find("<animate"), std::string::npos);

  EXPECT_EQ(run("render --out " + svg, kBentLine + "\n" + kLine + "\n").status, 0);
  EXPECT_NE(file_text(svg).find("<animate"), std::string::npos);

  const std::string never = temp_path("never.svg");
  std::remove(never.c_str());
  EXPECT_EQ(run("render --out " + never, kLine + "\n" + R"({"cells": [[0,0],[0,0]]})" "\n").status, 2);
  EXPECT_NE(stderr_text().find("line 2: duplicate cell"), std::string::npos);
  EXPECT_FALSE(std::ifstream(never).good());
  EXPECT_EQ(run("render --out " + never, kLine + "\n" + R"({"cells": [[0,0],[1,0]]})" "\n").status, 2);
  EXPECT_FALSE(std::ifstream(never).good());
  EXPECT_EQ(run("render --out " + never, "").status, 2);
  EXPECT_FALSE(std::ifstream(never).good());
}

TEST(CliRender, Pivot3dEnsemblesAreDrawnIsometric) {
  const std::string svg = temp_path("render3d.svg");
  std::remove(svg.c_str());
  const std::string a = R"({"cells": [[0,0,0],[0,1,0],[0,0,1]]})", b = R"({"cells": [[0,0,0],[0,1,0],[1,0,0]]})";
  ASSERT_EQ(run("render --swarm pivot3d --target box:2x2x2 --out " + svg, a + "\n").status, 0) << stderr_text();
  const std::string picture = file_text(svg);
  EXPECT_EQ(std::count(picture.begin(), picture.end(), '\n') > 10, true);
  EXPECT_NE(picture.find("<polygon"), std::string::npos);           // cube faces
  EXPECT_NE(picture.find("stroke-dasharray"), std::string::npos);   // the target's cells
  EXPECT_EQ(picture.find("<animate"), std::string::npos);
  ASSERT_EQ(run("render --swarm pivot3d --out " + svg, a + "\n" + b + "\n").status, 0);
  EXPECT_NE(file_text(svg).find("attributeName=\"display\""), std::string::npos);  // one picture per frame
  EXPECT_EQ(run("render --swarm pivot3d --out " + svg, kLine + "\n").status, 2);  // pairs for a 3D swarm
}

TEST(CliDemo, SolvesARandomEnsembleAndWritesTheAnimation) {
  const std::string svg = temp_path("demo.svg");
  std::remove(svg.c_str());
  const Result a = run("demo --seed 3 --out " + svg);
  ASSERT_EQ(a.status, 0) << stderr_text();
  EXPECT_NE(a.out.find("optimal solution to 'chair': "), std::string::npos) << a.out;
  EXPECT_TRUE(std::ifstream(svg).good());
  EXPECT_EQ(run("demo --seed 3 --out " + svg).out, a.out);  // seeded: identical
  EXPECT_EQ(run("demo --target sunshield --seed 1 --out " + svg).status, 0);
  EXPECT_EQ(run("demo --seed nope").status, 2);
}

}  // namespace

namespace {

TEST(CliBound, LowerBoundsPerLineAndErrors) {
  const Result r = run("bound --target line", kLine + "\n" + kBentLine + "\n" + R"({"cells": [[0,0],[1,0]]})" "\n");
  EXPECT_EQ(r.status, 2);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], nlohmann::json::parse(R"({"lower_bound": 0, "method": "assignment"})"));
  EXPECT_EQ(lines[1], nlohmann::json::parse(R"({"lower_bound": 1, "method": "assignment"})"));
  EXPECT_NE(error_of(lines[2]).find("line 3: wrong shape"), std::string::npos);
  const Result separable = run("bound --target line:9 --assignment-cubes 0", kBentLine + "\n");
  EXPECT_EQ(separable.status, 0);
  EXPECT_EQ(separable.lines()[0], nlohmann::json::parse(R"({"lower_bound": 1, "method": "separable"})"));
  EXPECT_EQ(run("bound --target rect:1x1", "").status, 2);
  EXPECT_EQ(run("bound --target line --assignment-cubes -1", "").status, 2);
}

TEST(CliPlan, MovesThatReachTheTargetOrAnError) {
  const Result r = run("plan --target line", kBentLine + "\n" + kLine + "\n" + "[1]\n");
  EXPECT_EQ(r.status, 2);
  const auto lines = r.lines();
  ASSERT_EQ(lines.size(), 3u);
  ASSERT_EQ(lines[0]["length"], 1);
  const auto move = lines[0]["moves"][0];
  EXPECT_EQ(move[0], 8) << "the bent cube moves back into the row";
  const auto legal = run("legal", kBentLine + "\n").lines()[0]["moves"];
  EXPECT_NE(std::find(legal.begin(), legal.end(), nlohmann::json({8, move[1], 8, 0})), legal.end());
  EXPECT_EQ(lines[1], nlohmann::json::parse(R"({"moves": [], "length": 0})"));
  EXPECT_NE(error_of(lines[2]).find("line 3"), std::string::npos);
  const Result stuck = run("plan --target line --max-moves 1 --search-cubes 0",
                           R"({"cells": [[0,0],[0,1],[0,2],[0,3],[0,4],[1,4],[1,5],[1,6],[1,7]]})" "\n");
  EXPECT_EQ(stuck.status, 2);
  EXPECT_NE(error_of(stuck.lines()[0]).find("no plan"), std::string::npos);
}

}  // namespace
