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

// Runs `cubeswarm ARGS < input` and returns its exit status and stdout (stderr goes to a file).
inline Result run(const std::string& args, const std::string& input = "") {
  const std::string in_path = temp_path("cli_input.txt");
  std::ofstream(in_path, std::ios::binary) << input;
  const std::string command =
      std::string(CUBESWARM_BINARY) + " " + args + " < " + in_path + " 2> " + temp_path("cli_stderr.txt");
  FILE* pipe = popen(command.c_str(), "r");
  Result r;
  if (!pipe) return r;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

inline std::string stderr_text() { return file_text(temp_path("cli_stderr.txt")); }

}  // namespace cubeswarm::testing
