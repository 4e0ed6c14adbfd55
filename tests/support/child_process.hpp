#pragma once
// The real build/bin/cubeswarm as a child process that a test can kill at any moment and whose peak
// memory it can read (fork/exec and wait4; cli_runner.hpp's popen can do neither).
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace cubeswarm::testing {

struct Exit {
  int status = -1;         ///< exit status when it exited, else -1
  int signal = 0;          ///< the signal that ended it, else 0
  long peak_rss_kb = 0;    ///< ru_maxrss of the process
};

class ChildProcess {
 public:
  /// Starts `binary args...` in directory `cwd` with stdout and stderr appended to `log`, as the leader
  /// of its own process group (so that whatever it starts can be waited for as a group).
  ChildProcess(const std::string& binary, const std::vector<std::string>& args, const std::string& cwd,
               const std::string& log) {
    std::vector<std::string> all = {binary};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Orphans of the group (children of a killed child) come back to this process, to be reaped.
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0 || ::dup2(fd, STDERR_FILENO) < 0 || ::chdir(cwd.c_str()) != 0)
        ::_exit(126);
      ::execv(binary.c_str(), argv.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);  // also here, so that the group exists before either side goes on
  }

  pid_t pid() const { return pid_; }

  /// Waits until it exits, or kills it with SIGKILL as soon as `time_to_kill()` says so (polled every 0.2 ms).
  Exit wait_or_kill_when(const std::function<bool()>& time_to_kill) {
    for (;;) {
      if (auto done = reap(WNOHANG)) return *done;
      if (time_to_kill()) {
        ::kill(pid_, SIGKILL);
        return *reap(0);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  Exit wait() { return *reap(0); }

  /// After it ended: true once no process of its group (its own children) is left within `timeout`;
  /// reaps those that ended.
  bool group_gone_within(std::chrono::duration<double> timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      while (::waitpid(-pid_, nullptr, WNOHANG) > 0) {
      }
      if (::kill(-pid_, 0) != 0 && errno == ESRCH) return true;
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

 private:
  std::optional<Exit> reap(int options) {
    int raw = 0;
    rusage usage{};
    pid_t got;
    while ((got = ::wait4(pid_, &raw, options, &usage)) < 0 && errno == EINTR) {
    }
    if (got == 0) return std::nullopt;
    if (got < 0) throw std::runtime_error("wait4 failed");
    Exit e;
    if (WIFEXITED(raw)) e.status = WEXITSTATUS(raw);
    if (WIFSIGNALED(raw)) e.signal = WTERMSIG(raw);
    e.peak_rss_kb = usage.ru_maxrss;
    return e;
  }

  pid_t pid_ = -1;
};

}  // namespace cubeswarm::testing
