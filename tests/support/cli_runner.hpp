#pragma once
// Runs the real build/bin/cubeswarm (path in CUBESWARM_BINARY) as a user would, through popen.
#include <gtest/gtest.h>

#include "support/text.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cubeswarm::testing {

struct Result {
  int status = -1;
  std::string out;  // stdout
  std::vector<nlohmann::json> lines() const {
    std::vector<nlohmann::json> parsed;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) parsed.push_back(nlohmann::json::parse(line));
    return parsed;
  }
};

// Per-test file names: ctest runs the tests of this file as parallel processes.
inline std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "cubeswarm_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
         name;
}

// Runs `PROGRAM ARGS < input` and returns its exit status and stdout (stderr goes to a file).
inline Result run_program(const std::string& program, const std::string& args, const std::string& input = "") {
  const std::string in_path = temp_path("cli_input.txt");
  std::ofstream(in_path, std::ios::binary) << input;
  const std::string command = program + " " + args + " < " + in_path + " 2> " + temp_path("cli_stderr.txt");
  FILE* pipe = popen(command.c_str(), "r");
  Result r;
  if (!pipe) return r;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

// Runs `cubeswarm ARGS < input`.
inline Result run(const std::string& args, const std::string& input = "") {
  return run_program(CUBESWARM_BINARY, args, input);
}

inline std::string stderr_text() { return file_text(temp_path("cli_stderr.txt")); }

// The JSON-lines contract (cli::answer_json_lines) against every kind of bad line: invalid UTF-8, NUL
// and control bytes, a lone carriage return, nesting deeper than any query, a huge line, numbers beyond
// double, beyond int64 and at its minimum, a string that is not UTF-8; then the query `good`.
inline std::string hostile_json_lines(const std::string& good) {
  return std::string("\xff\xfe") + good + "\n" + std::string("{\"cells\": [[0,0]\0]}", 17) + "\n" + std::string(1, '\0') +
         "\n" + "\x01\x02\x7f\n" + "\r\n" + std::string(100000, '[') + "\n" + "[" + std::string(500000, '1') + "]\n" +
         R"({"cells": [[1e400, 0]]})" "\n" + R"({"cells": [[18446744073709551616, 0]]})" "\n" +
         R"({"cells": [[-9223372036854775808, 0]]})" "\n" + R"({"cells": [["\xc3\x28", 0]]})" "\n" + good + "\n";
}
inline constexpr std::size_t kHostileLines = 12;

// Every line of hostile_json_lines got its own reply, in order: an error naming the line for each bad
// one, the answer for the good last one; exit status 2.
inline void expect_every_line_answered(const Result& r, const std::string& command) {
  EXPECT_EQ(r.status, 2) << command;
  std::vector<nlohmann::json> lines;
  ASSERT_NO_THROW(lines = r.lines()) << command << ": output is not JSON lines";
  ASSERT_EQ(lines.size(), kHostileLines) << command;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i)
    EXPECT_NE(lines[i].value("error", std::string()).find("line " + std::to_string(i + 1) + ":"), std::string::npos)
        << command << ": " << lines[i];
  EXPECT_FALSE(lines.back().contains("error")) << command << ": " << lines.back();
}

}  // namespace cubeswarm::testing
