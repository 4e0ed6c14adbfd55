#include "ppo/gloo_communicator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <torch/torch.h>

namespace cubeswarm::ppo {
namespace {

// c10d's messages carry a C++ backtrace after the first line.
std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

bool is_loopback(const std::string& host) { return host == "localhost" || host.rfind("127.", 0) == 0; }

}  // namespace

struct GlooCommunicator::Group {
  RankAddress address;
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> gloo;

  // Runs one collective, turning c10d's failure into an error that says which rank saw what.
  template <typename Start>
  void run(const char* what, Start start) {
    try {
      start()->wait();
    } catch (const std::exception& e) {
      throw std::runtime_error("rank " + std::to_string(address.rank) + " of " + std::to_string(address.world_size) +
                               ": " + what + " with the other ranks failed (has one of them stopped?): " +
                               first_line(e.what()));
    }
  }
};

GlooCommunicator::GlooCommunicator(const RankAddress& address) : group_(std::make_unique<Group>()) {
  group_->address = address;
  const auto timeout = std::chrono::milliseconds(std::llround(address.timeout_seconds * 1000));
  const std::string where = address.master_addr + ":" + std::to_string(address.master_port);
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = std::uint16_t(address.master_port);
    store_options.isServer = address.rank == 0;
    store_options.numWorkers = std::size_t(address.world_size);
    store_options.timeout = timeout;
    group_->store = c10::make_intrusive<c10d::TCPStore>(address.master_addr, store_options);

    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"))
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(interface));
    else if (is_loopback(address.master_addr))
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    else
      options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    group_->gloo = c10::make_intrusive<c10d::ProcessGroupGloo>(group_->store, address.rank, address.world_size, options);
    // No rank returns before every rank has joined: one that leaves at once (say, refusing its config)
    // closed its connections while another was still making them, which failed that one's join.
    group_->gloo->barrier()->wait();
  } catch (const std::exception& e) {
    throw std::runtime_error("rank " + std::to_string(address.rank) + " of " + std::to_string(address.world_size) +
                             ": could not join the other ranks at " + where + ": " + first_line(e.what()));
  }
}

GlooCommunicator::~GlooCommunicator() = default;

int GlooCommunicator::rank() const { return group_->address.rank; }
int GlooCommunicator::world_size() const { return group_->address.world_size; }

void GlooCommunicator::sum(at::Tensor& tensor) {
  std::vector<at::Tensor> tensors{tensor};
  group_->run("summing", [&] { return group_->gloo->allreduce(tensors); });
}

void GlooCommunicator::max(at::Tensor& tensor) {
  std::vector<at::Tensor> tensors{tensor};
  c10d::AllreduceOptions options;
  options.reduceOp = c10d::ReduceOp::MAX;
  group_->run("taking the maximum", [&] { return group_->gloo->allreduce(tensors, options); });
}

std::vector<std::string> GlooCommunicator::all_gather(const std::string& bytes) {
  const int ranks = world_size();
  // Gloo gathers tensors of one size: first every length, then every rank's bytes padded to the longest.
  auto gather = [&](const at::Tensor& mine) {
    std::vector<at::Tensor> input{mine};
    std::vector<std::vector<at::Tensor>> output(1);
    for (int r = 0; r < ranks; ++r) output[0].push_back(torch::empty_like(mine));
    group_->run("gathering", [&] { return group_->gloo->allgather(output, input); });
    return output[0];
  };
  const std::vector<at::Tensor> lengths = gather(torch::full({1}, std::int64_t(bytes.size()), torch::kInt64));
  std::int64_t longest = 0;
  for (const at::Tensor& n : lengths) longest = std::max(longest, n.item<std::int64_t>());
  at::Tensor mine = torch::zeros({std::max<std::int64_t>(longest, 1)}, torch::kUInt8);
  std::copy(bytes.begin(), bytes.end(), mine.data_ptr<std::uint8_t>());
  const std::vector<at::Tensor> padded = gather(mine);
  std::vector<std::string> result;
  for (int r = 0; r < ranks; ++r) {
    const char* data = reinterpret_cast<const char*>(padded[r].data_ptr<std::uint8_t>());
    result.emplace_back(data, std::size_t(lengths[r].item<std::int64_t>()));
  }
  return result;
}

}  // namespace cubeswarm::ppo
