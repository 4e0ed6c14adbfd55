#include "cubeswarm/plot_script.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace cubeswarm::cli {

std::vector<std::string> run_plot_script(const std::vector<std::string>& arguments) {
  const char* chosen = std::getenv("CUBESWARM_PYTHON");
  const std::string python = chosen && *chosen ? chosen : CUBESWARM_PYTHON, script = CUBESWARM_PLOT_SCRIPT;
  if (!std::filesystem::exists(script)) throw std::runtime_error("the plotting script " + script + " is missing");
  if (::access(python.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run " + python + " (" + std::strerror(errno) +
                             "), the Python that draws the charts: run scripts/setup (it installs Debian's "
                             "python3-matplotlib), or name another Python with matplotlib in CUBESWARM_PYTHON");
  std::vector<std::string> argv_text{python, script};
  argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& s : argv_text) argv.push_back(s.data());
  argv.push_back(nullptr);
  int out[2];
  if (::pipe(out) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {  // the script's stdout (its list of files) into the pipe, its stderr as ours
    ::close(out[0]);
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[1]);
    ::execv(python.c_str(), argv.data());
    std::cerr << "cannot start " << python << ": " << std::strerror(errno) << "\n";
    ::_exit(127);
  }
  ::close(out[1]);
  std::string printed;
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) != 0;) {
    if (n > 0) printed.append(buf, std::size_t(n));
    else if (errno != EINTR) break;
  }
  ::close(out[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(script + " did not draw the charts (" +
                             (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                                : std::string("killed by a signal")) +
                             "; its message is above)");
  try {
    return nlohmann::json::parse(printed).at("written").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(script + " printed no list of written files: " + e.what());
  }
}

}  // namespace cubeswarm::cli
