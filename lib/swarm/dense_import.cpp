#include "swarm/dense_import.hpp"

#include <stdexcept>
#include <string>

namespace cubeswarm::swarm {
namespace {

const nlohmann::json& field(const nlohmann::json& parent, const char* key, const std::string& where) {
  if (!parent.is_object() || !parent.contains(key)) throw std::invalid_argument(where + ": missing \"" + key + "\"");
  return parent.at(key);
}

float number(const nlohmann::json& j, const std::string& where) {
  if (!j.is_number()) throw std::invalid_argument(where + ": expected a number");
  return j.get<float>();
}

const nlohmann::json& array_of(const nlohmann::json& j, std::size_t size, const std::string& where) {
  if (!j.is_array() || j.size() != size)
    throw std::invalid_argument(where + ": expected an array of " + std::to_string(size) + " entries");
  return j;
}

// Checks that `kernel` is [outputs][inputs][k][k] numbers before anything is allocated for it (a few
// bytes of JSON would otherwise ask for a matrix of gigabytes).
void check_kernel_shape(const nlohmann::json& kernel, int outputs, int inputs, int k, const std::string& where) {
  for (const nlohmann::json& per_out : array_of(kernel, std::size_t(outputs), where))
    for (const nlohmann::json& rows : array_of(per_out, std::size_t(inputs), where))
      for (const nlohmann::json& row : array_of(rows, std::size_t(k), where))
        for (const nlohmann::json& value : array_of(row, std::size_t(k), where)) number(value, where);
}

// Kernel [out][in][k][k] into columns `first` + (r·k + c)·in + i of `matrix`, scaled.
void put_kernel(const nlohmann::json& kernel, int outputs, int inputs, int k, float scale, Eigen::Index first,
                Eigen::MatrixXf& matrix, const std::string& where) {
  array_of(kernel, std::size_t(outputs), where);
  for (int o = 0; o < outputs; ++o) {
    const nlohmann::json& per_out = array_of(kernel[o], std::size_t(inputs), where + "[" + std::to_string(o) + "]");
    for (int i = 0; i < inputs; ++i) {
      const nlohmann::json& rows = array_of(per_out[i], std::size_t(k), where);
      for (int r = 0; r < k; ++r) {
        const nlohmann::json& row = array_of(rows[r], std::size_t(k), where);
        for (int c = 0; c < k; ++c) matrix(o, first + Eigen::Index((r * k + c) * inputs + i)) = scale * number(row[c], where);
      }
    }
  }
}

// The conversion; a value of the wrong JSON type throws nlohmann's type_error.
ControllerWeights convert_export(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("format") || j["format"] != "cubeswarm-dense-v1")
    throw std::invalid_argument("not a cubeswarm-dense-v1 export (\"format\" missing or different)");
  if (const std::string swarm = j.value("swarm", std::string("pivot2d")); swarm != "pivot2d")
    throw std::invalid_argument("export is for swarm '" + swarm + "': the cube controller runs pivot2d models only");
  const std::string memory = j.value("memory", "none");
  if (memory != "none" && memory != "moved") throw std::invalid_argument("export: unknown memory \"" + memory + "\"");
  ControllerWeights w;
  w.family = field(j, "family", "export").get<std::string>();
  w.paper_variant = j.value("variant", "exact") == "paper";
  const bool mr = w.family == "mr";
  const nlohmann::json& layers = field(j, "layers", "export");
  if (!layers.is_array() || layers.empty()) throw std::invalid_argument("export: \"layers\" must be a non-empty array");
  // The first layer's inputs: presence, whether the cube moved (memory), its two runs (runs).
  int channels = 1 + (memory == "moved" ? 1 : 0) + (j.value("runs", false) ? 2 : 0);
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string where = "layers[" + std::to_string(l) + "]";
    const nlohmann::json& src = layers[l];
    ControllerLayer layer;
    const std::string kind = src.value("kind", "");
    layer.kind = expected_layer_kind(w.family, l);
    if (kind != (layer.kind == ControllerLayer::Kind::kPair ? "pair" : layer.kind == ControllerLayer::Kind::kSplit ? "split" : "single"))
      throw std::invalid_argument(where + ": kind '" + kind + "' does not fit family " + w.family);
    const bool pair = layer.kind == ControllerLayer::Kind::kPair;
    const nlohmann::json& first = field(src, pair ? "weight0" : "weight", where);
    if (!first.is_array() || first.empty() || !first[0].is_array() || first[0].empty() || !first[0][0].is_array())
      throw std::invalid_argument(where + ": weight must be [out][in][k][k]");
    layer.outputs = int(first.size());
    layer.inputs = int(first[0].size());
    layer.kernel = int(first[0][0].size());
    if (layer.inputs != channels) throw std::invalid_argument(where + ": takes " + std::to_string(layer.inputs) + " inputs, expected " + std::to_string(channels));
    check_kernel_shape(first, layer.outputs, layer.inputs, layer.kernel, where);
    if (pair) check_kernel_shape(field(src, "weight1", where), layer.outputs, layer.inputs, layer.kernel, where);
    const Eigen::Index width = Eigen::Index(layer.kernel) * layer.kernel * layer.inputs;
    layer.matrix.resize(layer.outputs, (pair ? 2 : 1) * width);
    put_kernel(first, layer.outputs, layer.inputs, layer.kernel, pair ? 0.5f : 1.0f, 0, layer.matrix, where);
    if (pair) put_kernel(field(src, "weight1", where), layer.outputs, layer.inputs, layer.kernel, 0.5f, width, layer.matrix, where);
    const nlohmann::json& bias = array_of(field(src, "bias", where), std::size_t(layer.outputs), where + ".bias");
    layer.bias.resize(layer.outputs);
    for (int o = 0; o < layer.outputs; ++o) layer.bias(o) = number(bias[o], where + ".bias");
    channels = layer.outputs;
    w.layers.push_back(std::move(layer));
  }
  const nlohmann::json& head = field(j, "policy_head", "export");
  w.head.resize(2, channels);
  if (mr) {
    for (int k = 0; k < 2; ++k) {
      const std::string key = k == 0 ? "weight0" : "weight1";
      const nlohmann::json& r = array_of(field(head, key.c_str(), "policy_head"), std::size_t(channels), "policy_head." + key);
      for (int c = 0; c < channels; ++c) w.head(k, c) = number(r[c], "policy_head." + key);
    }
    const float p = number(field(head, "bias", "policy_head"), "policy_head.bias");
    w.head_bias = {p, p};
  } else {
    const nlohmann::json& weight = array_of(field(head, "weight", "policy_head"), 2, "policy_head.weight");
    const nlohmann::json& bias = array_of(field(head, "bias", "policy_head"), 2, "policy_head.bias");
    for (int k = 0; k < 2; ++k) {
      const nlohmann::json& row = array_of(weight[k], std::size_t(channels), "policy_head.weight");
      for (int c = 0; c < channels; ++c) w.head(k, c) = number(row[c], "policy_head.weight");
      w.head_bias(k) = number(bias[k], "policy_head.bias");
    }
  }
  w.validate();
  return w;
}

}  // namespace

ControllerWeights weights_from_dense_export(const nlohmann::json& j) {
  try {
    return convert_export(j);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("cubeswarm-dense-v1 export: ") + e.what());
  }
}

}  // namespace cubeswarm::swarm
