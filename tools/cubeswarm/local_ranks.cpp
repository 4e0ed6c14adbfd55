#include "cubeswarm/local_ranks.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace cubeswarm::cli {

int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;  // the kernel picks a free one
  socklen_t length = sizeof address;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error(std::string("no free port on 127.0.0.1: ") + std::strerror(errno));
  return ntohs(address.sin_port);
}

namespace {

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
  return "stopped";
}

}  // namespace

int run_local_ranks(const std::vector<std::string>& arguments, int ranks, int port) {
  const pid_t launcher = ::getpid();
  std::vector<pid_t> children;
  for (int rank = 0; rank < ranks; ++rank) {
    std::vector<std::string> argv_text{"cubeswarm"};
    argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
    for (const std::string& s : {std::string("--rank"), std::to_string(rank), std::string("--world-size"),
                                 std::to_string(ranks), std::string("--master-addr"), std::string("127.0.0.1"),
                                 std::string("--master-port"), std::to_string(port)})
      argv_text.push_back(s);
    std::vector<char*> argv;
    for (std::string& s : argv_text) argv.push_back(s.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the ranks end with the launcher
      if (::getppid() != launcher) ::_exit(1);
      ::execv("/proc/self/exe", argv.data());
      std::cerr << "cubeswarm train: cannot start rank " << rank << ": " << std::strerror(errno) << "\n";
      ::_exit(127);
    }
    children.push_back(pid);
  }
  int result = 0;
  for (std::size_t running = children.size(); running > 0; --running) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    int rank = 0;
    while (children[rank] != pid) ++rank;
    children[rank] = 0;
    if (status == 0 || result != 0) continue;
    std::cerr << "cubeswarm train: rank " << rank << " of " << ranks << " " << describe_status(status)
              << "; stopping the other ranks\n";
    result = 1;
    for (pid_t other : children)
      if (other > 0) ::kill(other, SIGTERM);
  }
  return result;
}

}  // namespace cubeswarm::cli
