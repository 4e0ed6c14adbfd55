#include "gnn/model_io.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include <caffe2/serialize/inline_container.h>
#include <torch/torch.h>

#include "graph/file_io.hpp"

namespace cubeswarm::gnn {
namespace {

namespace fs = std::filesystem;
constexpr const char* kFormat = "cubeswarm-dense-v1";

nlohmann::json tensor_to_json(const torch::Tensor& t) {
  if (t.dim() == 0) return t.item<double>();
  nlohmann::json array = nlohmann::json::array();
  for (std::int64_t i = 0; i < t.size(0); ++i) array.push_back(tensor_to_json(t[i]));
  return array;
}

void flatten_json(const nlohmann::json& j, const std::vector<std::int64_t>& shape, std::size_t dim,
                  const std::string& where, std::vector<double>& out) {
  if (dim == shape.size()) {
    if (!j.is_number()) throw std::invalid_argument(where + ": expected a number");
    out.push_back(j.get<double>());
    return;
  }
  if (!j.is_array() || std::int64_t(j.size()) != shape[dim])
    throw std::invalid_argument(where + ": expected an array of " + std::to_string(shape[dim]) + " entries at depth " +
                                std::to_string(dim));
  for (const auto& item : j) flatten_json(item, shape, dim + 1, where, out);
}

torch::Tensor tensor_from_json(const nlohmann::json& parent, const std::string& key, std::vector<std::int64_t> shape,
                               c10::ScalarType dtype, const std::string& where) {
  if (!parent.contains(key)) throw std::invalid_argument(where + ": missing \"" + key + "\"");
  std::vector<double> values;
  flatten_json(parent.at(key), shape, 0, where + "." + key, values);
  return torch::tensor(values, torch::kDouble).reshape(shape).to(dtype);
}

// A whole number in [low, high] (get<int>() of 1e300 is undefined, of 3.5 quietly 3).
int small_int(const nlohmann::json& v, const std::string& what, int low, int high) {
  if (!v.is_number_integer() || (v.is_number_unsigned() ? v.get<std::uint64_t>() > std::uint64_t(high)
                                                        : v.get<std::int64_t>() < low || v.get<std::int64_t>() > high))
    throw std::invalid_argument("dense model: \"" + what + "\" must be a whole number in [" + std::to_string(low) + ", " +
                                std::to_string(high) + "], got " + v.dump());
  return int(v.get<std::int64_t>());
}

// Shape of a nested array (first element at each depth), for reading kernels of unknown size.
std::vector<std::int64_t> shape_of(const nlohmann::json& j) {
  std::vector<std::int64_t> shape;
  for (const nlohmann::json* p = &j; p->is_array() && !p->empty(); p = &(*p)[0]) shape.push_back(std::int64_t(p->size()));
  return shape;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path.string());
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// model.pt is LibTorch's module archive (a zip of TorchScript code, a pickled module layout and one raw
// record per tensor). LibTorch's reader parses that code and crashed on damaged code (a SEGV in
// ScriptTypeParser, found by fuzz_model_dir), so the parameters are read from the tensor records alone:
// which record holds which parameter is learnt from an archive of this config whose parameter i is
// filled with i + 1; the file must hold the same tensor records, each as long as the reference's. Its
// other records (code, layout; their names carry LibTorch's per-process type numbering) are not read.
// Nothing in the file is parsed but the zip directory. Throws std::invalid_argument (c10::Error from the
// zip reader).
void read_parameters(const fs::path& archive_path, PolicyNetImpl& net) {
  std::string reference_bytes;
  {
    torch::NoGradGuard no_grad;
    PolicyNet marked(net.config());
    const std::vector<torch::Tensor> params = marked->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) params[i].fill_(float(i + 1));
    torch::serialize::OutputArchive reference;
    marked->save(reference);
    reference.save_to([&](const void* data, std::size_t size) {
      reference_bytes.append(static_cast<const char*>(data), size);
      return size;
    });
  }
  std::istringstream reference_stream(reference_bytes);
  caffe2::serialize::PyTorchStreamReader expected(&reference_stream), actual(archive_path.string());
  auto tensor_records = [](caffe2::serialize::PyTorchStreamReader& reader) {
    std::vector<std::string> names = reader.getAllRecords();
    names.erase(std::remove_if(names.begin(), names.end(), [](const std::string& n) { return n.rfind("data/", 0) != 0; }),
                names.end());
    std::sort(names.begin(), names.end());
    return names;
  };
  const std::vector<std::string> names = tensor_records(expected);
  if (tensor_records(actual) != names)
    throw std::invalid_argument(archive_path.string() + ": holds other tensor records than the " +
                                std::to_string(names.size()) + " of this config's model archive");
  torch::NoGradGuard no_grad;
  const std::vector<torch::Tensor> params = net.parameters();
  std::vector<bool> filled(params.size(), false);
  for (const std::string& name : names) {
    const auto [want, want_size] = expected.getRecord(name);
    const auto [got, got_size] = actual.getRecord(name);
    if (got_size != want_size)
      throw std::invalid_argument(archive_path.string() + ": record " + name + " has " + std::to_string(got_size) +
                                  " bytes, this config's model archive " + std::to_string(want_size));
    float marker = 0;
    if (want_size >= sizeof marker) std::memcpy(&marker, want.get(), sizeof marker);
    const std::size_t i = std::size_t(marker) - 1;
    if (marker < 1 || i >= params.size() || float(i + 1) != marker || filled[i] ||
        std::size_t(params[i].numel()) * sizeof(float) != want_size)
      throw std::logic_error("model archive: record " + name + " matches no parameter of the reference");
    std::memcpy(params[i].data_ptr<float>(), got.get(), want_size);
    filled[i] = true;
  }
  if (std::find(filled.begin(), filled.end(), false) != filled.end())
    throw std::logic_error("model archive: a parameter has no record in the reference");
}

}  // namespace

nlohmann::json model_metadata(const PolicyNetImpl& net) {
  nlohmann::json j = net.config().to_json();
  j["parameters"] = net.parameter_count();
  j["radius"] = net.receptive_radius();
  return j;
}

void save_model(const PolicyNet& net, const std::string& dir) {
  const fs::path target = fs::absolute(dir);
  const fs::path staging = target.string() + ".tmp-" + std::to_string(::getpid());
  const fs::path retired = target.string() + ".old-" + std::to_string(::getpid());
  try {
    fs::remove_all(staging);
    fs::create_directories(staging);
    torch::serialize::OutputArchive archive;
    const PolicyNet as_float(net->config());
    {
      torch::NoGradGuard no_grad;
      const auto src = net->parameters(), dst = as_float->parameters();
      for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
    }
    as_float->save(archive);
    archive.save_to((staging / "model.pt").string());
    write_file_atomically((staging / "model.json").string(), model_metadata(*net).dump(2) + "\n");
    if (fs::exists(target)) {
      if (!fs::is_directory(target) || !fs::exists(target / "model.json"))
        throw std::runtime_error(target.string() + " exists and is not a model directory");
      fs::rename(target, retired);
    }
    fs::rename(staging, target);
    fs::remove_all(retired);
  } catch (const std::exception& e) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw std::runtime_error("cannot save model to " + target.string() + ": " + e.what());
  }
}

PolicyNet load_model(const std::string& dir) {
  const fs::path json_path = fs::path(dir) / "model.json", archive_path = fs::path(dir) / "model.pt";
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(read_text(json_path));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(json_path.string() + ": not valid JSON: " + e.what());
  }
  ModelConfig config;
  try {
    config = ModelConfig::from_json(meta);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(json_path.string() + ": " + e.what());
  }
  PolicyNet net(config);
  if (meta.contains("parameters") && meta["parameters"] != net->parameter_count())
    throw std::invalid_argument(json_path.string() + ": says " + meta["parameters"].dump() + " parameters, the config has " +
                                std::to_string(net->parameter_count()));
  if (!fs::exists(archive_path)) throw std::invalid_argument("cannot read " + archive_path.string());
  try {
    read_parameters(archive_path, *net);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const c10::Error& e) {
    throw std::invalid_argument(archive_path.string() + ": does not hold this model's parameters: " + e.what_without_backtrace());
  } catch (const std::exception& e) {  // e.g. torch::jit::ErrorReport from a damaged archive
    throw std::invalid_argument(archive_path.string() + ": is not a readable model archive: " + e.what());
  }
  return net;
}

nlohmann::json export_dense(const PolicyNetImpl& net) {
  torch::NoGradGuard no_grad;
  const DenseModel model = dense_model(net);
  nlohmann::json layers = nlohmann::json::array();
  for (const DenseLayer& layer : model.layers) {
    nlohmann::json j{{"kind", layer.kind}, {"bias", tensor_to_json(layer.bias)}};
    if (layer.kind == "pair") {
      j["weight0"] = tensor_to_json(layer.weight0);
      j["weight1"] = tensor_to_json(layer.weight1);
    } else {
      j["weight"] = tensor_to_json(layer.weight0);
    }
    layers.push_back(j);
  }
  nlohmann::json policy_head;
  if (model.family == "mr")
    policy_head = {{"weight0", tensor_to_json(model.policy_weight[0])},
                   {"weight1", tensor_to_json(model.policy_weight[1])},
                   {"bias", model.policy_bias[0].item<double>()}};
  else
    policy_head = {{"weight", tensor_to_json(model.policy_weight)}, {"bias", tensor_to_json(model.policy_bias)}};
  nlohmann::json exported = {
      {"format", kFormat},
      {"family", model.family},
      {"kernel", model.kernel},
      {"variant", model.variant},
      {"layers", layers},
      {"policy_head", policy_head},
      {"value_head", {{"weight", tensor_to_json(model.value_weight)}, {"bias", model.value_bias[0].item<double>()}}}};
  if (net.config().swarm != "pivot2d") {  // pivot2d's exports stay as SPEC §5 has them
    exported["swarm"] = net.config().swarm;
    exported["actions"] = net.config().actions;
  }
  if (model.dimension != 2) exported["dimension"] = model.dimension;  // conv3d kernels [out][in][k][k][k]
  if (net.config().reads_memory()) exported["memory"] = net.config().memory;  // input channels [presence, moved]
  if (net.config().runs) exported["runs"] = true;  // then one input channel per axis: the runs, longest first, over N
  return exported;
}

namespace {

// The conversion; a value of the wrong JSON type throws nlohmann's type_error.
DenseModel convert_export(const nlohmann::json& j, c10::ScalarType dtype) {
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw std::invalid_argument(std::string("not a ") + kFormat + " file (\"format\" missing or different)");
  DenseModel model;
  std::string memory;
  try {
    model.family = j.at("family").get<std::string>();
    model.kernel = small_int(j.at("kernel"), "kernel", 1, ModelConfig::kMaxKernel);
    model.variant = j.value("variant", "exact");
    model.actions = j.contains("actions") ? small_int(j["actions"], "actions", 1, ModelConfig::kMaxActions) : 2;
    model.dimension = j.contains("dimension") ? small_int(j["dimension"], "dimension", 2, 3) : 2;
    memory = j.value("memory", "none");
    model.runs = j.value("runs", false);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("dense model header: ") + e.what());
  }
  if (model.family != "cnn" && model.family != "rot" && model.family != "mr")
    throw std::invalid_argument("dense model: unknown family '" + model.family + "'");
  if (model.family != "cnn" && model.actions != 2)
    throw std::invalid_argument("dense model: family " + model.family + " has 2 actions per cube, got " +
                                std::to_string(model.actions));
  if (!j.contains("layers") || !j["layers"].is_array() || j["layers"].empty())
    throw std::invalid_argument("dense model: \"layers\" must be a non-empty array");
  if (memory != "none" && memory != "moved") throw std::invalid_argument("dense model: unknown memory '" + memory + "'");
  std::int64_t channels = CubeInputs{memory == "moved", model.runs}.channels(model.dimension);
  for (std::size_t l = 0; l < j["layers"].size(); ++l) {
    const nlohmann::json& src = j["layers"][l];
    const std::string where = "layers[" + std::to_string(l) + "]";
    DenseLayer layer;
    layer.kind = src.value("kind", "");
    const bool pair = layer.kind == "pair";
    if (layer.kind != (model.family == "mr" ? (l == 0 ? "split" : "pair") : "single"))
      throw std::invalid_argument(where + ": kind '" + layer.kind + "' does not fit family " + model.family);
    const std::vector<std::int64_t> shape = shape_of(src.value(pair ? "weight0" : "weight", nlohmann::json()));
    const bool cubic_kernel = shape.size() == std::size_t(2 + model.dimension) &&
                              std::all_of(shape.begin() + 2, shape.end(), [&](std::int64_t k) { return k == shape[2]; });
    if (!cubic_kernel || shape[1] != channels || shape[2] % 2 == 0)
      throw std::invalid_argument(where + ": weight must be [out][" + std::to_string(channels) + "][k][k]" +
                                  (model.dimension == 3 ? "[k]" : "") + ", k odd");
    layer.weight0 = tensor_from_json(src, pair ? "weight0" : "weight", shape, dtype, where);
    if (pair) layer.weight1 = tensor_from_json(src, "weight1", shape, dtype, where);
    layer.bias = tensor_from_json(src, "bias", {shape[0]}, dtype, where);
    channels = shape[0];
    model.layers.push_back(layer);
  }
  const nlohmann::json head = j.value("policy_head", nlohmann::json::object());
  if (model.family == "mr") {
    model.policy_weight = torch::stack({tensor_from_json(head, "weight0", {channels}, dtype, "policy_head"),
                                        tensor_from_json(head, "weight1", {channels}, dtype, "policy_head")});
    model.policy_bias = tensor_from_json(head, "bias", {}, dtype, "policy_head").reshape({1});
  } else {
    model.policy_weight = tensor_from_json(head, "weight", {model.actions, channels}, dtype, "policy_head");
    model.policy_bias = tensor_from_json(head, "bias", {model.actions}, dtype, "policy_head");
  }
  const nlohmann::json value = j.value("value_head", nlohmann::json::object());
  model.value_weight = tensor_from_json(value, "weight", {channels}, dtype, "value_head");
  model.value_bias = tensor_from_json(value, "bias", {}, dtype, "value_head").reshape({1});
  return model;
}

}  // namespace

DenseModel dense_model_from_json(const nlohmann::json& j, c10::ScalarType dtype) {
  try {
    return convert_export(j, dtype);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string(kFormat) + " export: " + e.what());
  }
}

}  // namespace cubeswarm::gnn
