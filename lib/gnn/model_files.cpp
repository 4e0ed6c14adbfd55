#include "gnn/model_files.hpp"

#include <torch/torch.h>

#include "gnn/model_io.hpp"
#include "gnn/orthogonal_init.hpp"

namespace cubeswarm::gnn {

nlohmann::json create_model(const ModelConfig& config, std::uint64_t seed, const std::string& dir) {
  PolicyNet net(config);
  orthogonal_init(*net, seed);
  save_model(net, dir);
  return model_metadata(*net);
}

nlohmann::json model_info(const std::string& dir) { return model_metadata(*load_model(dir)); }

nlohmann::json export_dense_file(const std::string& dir) { return export_dense(*load_model(dir)); }

struct PolicyEvaluator::Model {
  PolicyNet net;
};

PolicyEvaluator::PolicyEvaluator(const std::string& dir) : model_(new Model{load_model(dir)}) {}
PolicyEvaluator::~PolicyEvaluator() = default;

nlohmann::json PolicyEvaluator::evaluate(const graph::Ensemble& ensemble, const std::vector<std::uint8_t>& moved) const {
  torch::NoGradGuard no_grad;
  const ModelConfig& config = model_->net->config();
  if (!moved.empty() && int(moved.size()) != ensemble.size())
    throw std::invalid_argument("\"moved\" has " + std::to_string(moved.size()) + " entries for " +
                                std::to_string(ensemble.size()) + " cubes");
  const std::vector<std::uint8_t> none(moved.empty() ? std::size_t(ensemble.size()) : 0, 0);
  const CubeMemory memory = config.reads_memory() ? CubeMemory{moved.empty() ? none.data() : moved.data()} : CubeMemory{};
  const PolicyOutput out = model_->net->forward(make_batch({&ensemble}, config.kernel, config.lattice(), memory));
  const torch::Tensor logits = out.logits.to(torch::kDouble).contiguous();
  const double* l = logits.data_ptr<double>();
  nlohmann::json rows = nlohmann::json::array();
  const std::int64_t actions = logits.size(1);
  for (int i = 0; i < ensemble.size(); ++i) rows.push_back(std::vector<double>(l + actions * i, l + actions * (i + 1)));
  return {{"logits", rows}, {"value", out.value[0].item<double>()}};
}

}  // namespace cubeswarm::gnn
