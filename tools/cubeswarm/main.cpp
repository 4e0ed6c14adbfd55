// cubeswarm: dispatches to the subcommands registered by the cmd_*.cpp files.
#include <cstring>
#include <exception>
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "gnn/blas_check.hpp"
#include "graph/allocator.hpp"

namespace {

void print_usage(std::ostream& os) {
  os << "usage: cubeswarm <subcommand> [options]   (cubeswarm <subcommand> --help for details)\n\nsubcommands:\n";
  for (const auto& [name, command] : cubeswarm::cli::commands())
    os << "  " << name << std::string(name.size() < 16 ? 16 - name.size() : 1, ' ') << command.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  cubeswarm::keep_freed_memory_for_reuse();
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const auto& table = cubeswarm::cli::commands();
  const auto it = table.find(argv[1]);
  if (it == table.end()) {
    std::cerr << "cubeswarm: unknown subcommand '" << argv[1] << "'\n";
    print_usage(std::cerr);
    return 2;
  }
  if (const std::string warning = cubeswarm::gnn::slow_blas_warning(); !warning.empty())
    std::cerr << "cubeswarm: warning: " << warning << "\n";
  try {
    return it->second.run(argc - 1, argv + 1);
  } catch (const cubeswarm::cli::UsageError& e) {
    std::cerr << "cubeswarm " << argv[1] << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cubeswarm " << argv[1] << ": error: " << e.what() << "\n";
    return 1;
  }
}
