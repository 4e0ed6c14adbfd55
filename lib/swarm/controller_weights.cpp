#include "swarm/controller_weights.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "graph/file_io.hpp"

namespace cubeswarm::swarm {
namespace {

constexpr char kMagic[8] = {'c', 's', 'w', 'c', 't', 'l', '0', '1'};  // cubeswarm-controller-v1
constexpr std::int32_t kMaxDimension = 1 << 16;

int blocks_of(ControllerLayer::Kind kind) { return kind == ControllerLayer::Kind::kPair ? 2 : 1; }


void put_i32(std::ostream& out, std::int32_t v) {
  unsigned char b[4];
  for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>(std::uint32_t(v) >> (8 * i));
  out.write(reinterpret_cast<const char*>(b), 4);
}

void put_floats(std::ostream& out, const float* data, std::size_t n) {
  static_assert(sizeof(float) == 4);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t bits;
    std::memcpy(&bits, &data[i], 4);
    put_i32(out, std::int32_t(bits));
  }
}

class Reader {
 public:
  Reader(std::istream& in, std::string where) : in_(in), where_(std::move(where)) {}
  std::int32_t i32(const char* what) {
    unsigned char b[4];
    if (!in_.read(reinterpret_cast<char*>(b), 4)) fail(std::string("truncated at ") + what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(b[i]) << (8 * i);
    return std::int32_t(v);
  }
  std::int32_t dimension(const char* what, std::int32_t low) {
    const std::int32_t v = i32(what);
    if (v < low || v > kMaxDimension) fail(std::string(what) + " " + std::to_string(v) + " out of range");
    return v;
  }
  void floats(float* data, std::size_t n, const char* what) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t bits = std::uint32_t(i32(what));
      std::memcpy(&data[i], &bits, 4);
    }
  }
  [[noreturn]] void fail(const std::string& message) const { throw std::invalid_argument(where_ + ": " + message); }
  std::istream& in() { return in_; }

 private:
  std::istream& in_;
  std::string where_;
};

}  // namespace

ControllerLayer::Kind expected_layer_kind(const std::string& family, std::size_t layer) {
  if (family != "mr") return ControllerLayer::Kind::kSingle;
  return layer == 0 ? ControllerLayer::Kind::kSplit : ControllerLayer::Kind::kPair;
}

int ControllerWeights::receptive_radius() const {
  int r = 0;
  for (const ControllerLayer& layer : layers) r += layer.radius();
  return r;
}

std::size_t ControllerWeights::parameter_floats() const {
  std::size_t n = std::size_t(head.size()) + 2;
  for (const ControllerLayer& layer : layers) n += std::size_t(layer.matrix.size() + layer.bias.size());
  return n;
}

void ControllerWeights::validate() const {
  if (family != "cnn" && family != "rot" && family != "mr") throw std::invalid_argument("controller weights: unknown family '" + family + "'");
  if (layers.empty()) throw std::invalid_argument("controller weights: no layers");
  int channels = layers.front().inputs;  // presence (1), memory (2), runs (3), both (4)
  if (channels < 1 || channels > 4)
    throw std::invalid_argument("controller weights: the first layer reads 1 to 4 inputs per cube (presence, memory, runs), got " +
                                std::to_string(channels));
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const ControllerLayer& layer = layers[l];
    const std::string where = "controller weights: layer " + std::to_string(l) + ": ";
    if (layer.kind != expected_layer_kind(family, l)) throw std::invalid_argument(where + "kind does not fit family " + family);
    if (layer.kernel < 1 || layer.kernel % 2 == 0) throw std::invalid_argument(where + "kernel must be odd");
    if (layer.inputs != channels) throw std::invalid_argument(where + "takes " + std::to_string(layer.inputs) + " inputs, the previous layer gives " + std::to_string(channels));
    if (layer.matrix.rows() != layer.outputs ||
        layer.matrix.cols() != blocks_of(layer.kind) * layer.kernel * layer.kernel * layer.inputs || layer.bias.size() != layer.outputs)
      throw std::invalid_argument(where + "matrix or bias of the wrong shape");
    channels = layer.outputs;
  }
  if (head.rows() != 2 || head.cols() != channels) throw std::invalid_argument("controller weights: head must be [2 × " + std::to_string(channels) + "]");
}

void write_controller_weights(std::ostream& out, const ControllerWeights& w) {
  w.validate();
  out.write(kMagic, sizeof kMagic);
  const std::int32_t family = w.family == "cnn" ? 0 : w.family == "rot" ? 1 : 2;
  put_i32(out, family);
  put_i32(out, w.paper_variant);
  put_i32(out, std::int32_t(w.layers.size()));
  for (const ControllerLayer& layer : w.layers) {
    put_i32(out, std::int32_t(layer.kind));
    put_i32(out, layer.kernel);
    put_i32(out, layer.inputs);
    put_i32(out, layer.outputs);
    put_floats(out, layer.matrix.data(), std::size_t(layer.matrix.size()));
    put_floats(out, layer.bias.data(), std::size_t(layer.bias.size()));
  }
  put_floats(out, w.head.data(), std::size_t(w.head.size()));
  put_floats(out, w.head_bias.data(), 2);
}

ControllerWeights read_controller_weights(std::istream& in, const std::string& where) {
  Reader r(in, where);
  char magic[sizeof kMagic];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0)
    r.fail("not a cubeswarm-controller-v1 file (magic missing)");
  ControllerWeights w;
  const std::int32_t family = r.i32("family");
  if (family < 0 || family > 2) r.fail("unknown family code " + std::to_string(family));
  w.family = family == 0 ? "cnn" : family == 1 ? "rot" : "mr";
  w.paper_variant = r.i32("variant") != 0;
  const std::int32_t layers = r.dimension("layer count", 1);
  if (layers > 64) r.fail("layer count " + std::to_string(layers) + " out of range");
  for (std::int32_t l = 0; l < layers; ++l) {
    ControllerLayer layer;
    const std::int32_t kind = r.i32("layer kind");
    if (kind < 0 || kind > 2) r.fail("layer " + std::to_string(l) + ": unknown kind " + std::to_string(kind));
    layer.kind = ControllerLayer::Kind(kind);
    if (layer.kind != expected_layer_kind(w.family, std::size_t(l))) r.fail("layer " + std::to_string(l) + ": kind " + std::to_string(kind) + " does not fit family " + w.family);
    layer.kernel = r.dimension("kernel", 1);
    if (layer.kernel > 15) r.fail("layer " + std::to_string(l) + ": kernel " + std::to_string(layer.kernel) + " out of range");
    layer.inputs = r.dimension("inputs", 1);
    layer.outputs = r.dimension("outputs", 1);
    const std::int64_t cols = std::int64_t(blocks_of(layer.kind)) * layer.kernel * layer.kernel * layer.inputs;
    if (cols * layer.outputs > (std::int64_t(1) << 28)) r.fail("layer " + std::to_string(l) + ": too large");
    layer.matrix.resize(layer.outputs, Eigen::Index(cols));
    r.floats(layer.matrix.data(), std::size_t(layer.matrix.size()), "layer weights");
    layer.bias.resize(layer.outputs);
    r.floats(layer.bias.data(), std::size_t(layer.outputs), "layer bias");
    w.layers.push_back(std::move(layer));
  }
  w.head.resize(2, w.layers.back().outputs);
  r.floats(w.head.data(), std::size_t(w.head.size()), "head");
  r.floats(w.head_bias.data(), 2, "head bias");
  if (in.peek() != std::char_traits<char>::eof()) r.fail("trailing bytes after the head");
  try {
    w.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return w;
}

void save_controller_weights(const std::string& path, const ControllerWeights& weights) {
  std::ostringstream out(std::ios::binary);
  write_controller_weights(out, weights);
  write_file_atomically(path, out.str());
}

ControllerWeights load_controller_weights(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path);
  return read_controller_weights(in, path);
}

}  // namespace cubeswarm::swarm
