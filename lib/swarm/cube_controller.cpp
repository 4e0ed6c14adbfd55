#include "swarm/cube_controller.hpp"

#include <algorithm>
#include <stdexcept>

#include "env/moves.hpp"
#include "graph/ensemble.hpp"
#include "graph/straight_runs.hpp"

namespace cubeswarm::swarm {

CubeController::CubeController(const ControllerWeights& weights, int id, int window, int connectivity_radius)
    : weights_(&weights), id_(id), window_(window), side_(2 * window + 1), connectivity_radius_(connectivity_radius) {
  for (const ControllerLayer& layer : weights.layers)
    if (layer.radius() > window) throw std::invalid_argument("cube controller: map window smaller than a stencil");
  if (window < std::max(2, connectivity_radius)) throw std::invalid_argument("cube controller: map window smaller than the move rules' reach");
  map_.assign(std::size_t(side_) * side_, -1);
  inputs_.resize(weights.layers.size());
  own_.resize(weights.layers.size());
  for (std::size_t l = 0; l < weights.layers.size(); ++l) {
    inputs_[l].assign(std::size_t(side_) * side_ * input_width(int(l)), 0.0f);
    own_[l].assign(std::size_t(weights.blocks() ? 2 : 1) * weights.layers[l].outputs, 0.0f);
  }
}

int CubeController::input_width(int layer) const {
  // Layer 0 reads presence from the map; what arrives by message is the cubes' memory and runs, if any.
  return layer == 0 ? weights_->layers.front().inputs - 1 : (weights_->blocks() ? 2 : 1) * weights_->layers[std::size_t(layer)].inputs;
}

int CubeController::slot(graph::Cell o) const {
  if (std::abs(o.x) > window_ || std::abs(o.y) > window_) return -1;
  return (o.y + window_) * side_ + (o.x + window_);
}

void CubeController::begin_decision(const std::array<bool, 4>& contacts) {
  contacts_ = contacts;
  for (const auto& [cube, route] : routes_)
    if (const int s = slot(route.offset); s >= 0) map_[std::size_t(s)] = -1;
  routes_.clear();
  map_[std::size_t(slot({0, 0}))] = id_;
  for (auto& v : inputs_) std::fill(v.begin(), v.end(), 0.0f);  // a cube that is not heard from counts as absent
  votes_heard_.clear();
  beyond_.fill(0);
  vote_ = best_heard_ = Vote{};
  multiply_adds_ = 0;
  ++decisions_;
}

void CubeController::flood(const Message& m, int except_face) {
  for (int f = 0; f < 4; ++f)
    if (contacts_[f] && f != except_face) {
      Message copy = m;
      if (m.kind == Message::Kind::kBeacon) copy.displacement = m.displacement + graph::kFaceOffsets[f];  // holder − origin
      outbox_.emplace_back(f, std::move(copy));
    }
}

void CubeController::send_within(int radius, const Message& m) {
  for (const auto& [cube, route] : routes_)
    if (graph::chebyshev(route.offset, {0, 0}) <= radius) {
      Message copy = m;
      copy.destination = cube;
      unicast(std::move(copy), route.offset);
    }
}

void CubeController::start_discovery(int ttl) {
  ttl_ = ttl;
  if (ttl <= 0) return;
  Message beacon;
  beacon.kind = Message::Kind::kBeacon;
  beacon.origin = id_;
  beacon.hops = 1;
  flood(beacon, -1);
}

void CubeController::unicast(Message message, graph::Cell destination_offset) {
  const auto route = routes_.find(message.destination);
  if (route == routes_.end()) {
    ++undeliverable_;
    return;
  }
  message.displacement = graph::Cell{0, 0} - destination_offset;  // origin − destination, from the origin
  message.hops = 1;
  outbox_.emplace_back(route->second.face, std::move(message));
}

void CubeController::receive(Message m, int face) {
  if (m.kind == Message::Kind::kBeacon) {
    if (m.origin == id_ || routes_.count(m.origin)) return;  // a longer (or equal) route: the first one stays
    const graph::Cell offset = graph::Cell{0, 0} - m.displacement;
    routes_.emplace(m.origin, Route{offset, face, m.hops});
    if (const int s = slot(offset); s >= 0) map_[std::size_t(s)] = m.origin;
    if (m.hops >= ttl_) return;
    m.hops += 1;
    flood(m, face);
    return;
  }
  if (m.kind == Message::Kind::kRunCount) {  // from the face neighbour: pass the count on along the line
    beyond_[std::size_t(face)] = m.count;
    if (contacts_[std::size_t(graph::opposite_face(face))]) send_run_count(graph::opposite_face(face));
    return;
  }
  if (m.kind == Message::Kind::kConsensus) {
    const Vote heard{m.score, m.action, m.moved_at};
    if (heard.beats(best_heard_)) best_heard_ = heard, best_changed_ = true;
    return;
  }
  if (m.destination != id_) {  // relay
    const auto route = routes_.find(m.destination);
    if (route == routes_.end()) {
      ++undeliverable_;
      return;
    }
    m.hops += 1;
    outbox_.emplace_back(route->second.face, std::move(m));
    return;
  }
  if (m.kind == Message::Kind::kActivation) {
    const int s = slot(m.displacement);
    const std::size_t width = std::size_t(input_width(m.layer + 1));
    if (s < 0 || m.payload.size() != width) return;
    std::copy(m.payload.begin(), m.payload.end(), inputs_[std::size_t(m.layer + 1)].begin() + std::ptrdiff_t(std::size_t(s) * width));
  } else if (m.kind == Message::Kind::kScore) {
    votes_heard_.push_back({m.score, m.action, m.moved_at});
  }
}

void CubeController::send_run_count(int face) {
  Message m;
  m.kind = Message::Kind::kRunCount;
  m.origin = id_;
  m.count = 1 + beyond_[std::size_t(graph::opposite_face(face))];
  outbox_.emplace_back(face, std::move(m));
}

void CubeController::start_run_count(int swarm_size) {
  swarm_size_ = swarm_size;
  for (int f = 0; f < 4; ++f)
    if (contacts_[std::size_t(f)] && !contacts_[std::size_t(graph::opposite_face(f))]) send_run_count(f);
}

std::array<int, 2> CubeController::runs() const {
  return {1 + beyond_[graph::kEast] + beyond_[graph::kWest], 1 + beyond_[graph::kNorth] + beyond_[graph::kSouth]};
}

void CubeController::send_inputs_of(int layer) {
  const int radius = weights_->layers[std::size_t(layer)].radius();
  std::vector<float> read;  // layer 0's inputs beside presence, as gnn::initial_features has them
  if (layer == 0) {
    if (weights_->memory()) read.push_back(moved_at_ > 0 ? 1.0f : 0.0f);
    if (weights_->runs()) {
      const std::array<int, 2> r = runs();
      double fractions[2];
      graph::run_inputs(r.data(), 2, swarm_size_, fractions);
      read.push_back(float(fractions[0]));
      read.push_back(float(fractions[1]));
    }
  }
  const std::vector<float>& mine = layer == 0 ? read : own_[std::size_t(layer - 1)];
  // The cube's own input slot is filled directly; the others arrive by message.
  const std::size_t width = std::size_t(input_width(layer));
  std::copy(mine.begin(), mine.end(), inputs_[std::size_t(layer)].begin() + std::ptrdiff_t(std::size_t(slot({0, 0})) * width));
  if (radius == 0) return;
  Message m;
  m.kind = Message::Kind::kActivation;
  m.origin = id_;
  m.layer = layer - 1;
  m.payload = mine;
  send_within(radius, m);
}

void CubeController::compute_layer(int l) {
  const ControllerLayer& layer = weights_->layers[std::size_t(l)];
  const int k = layer.kernel, h = k / 2, in = layer.inputs;
  const bool blocks = weights_->blocks();
  const int per_offset = input_width(l);  // floats stored per map cell for this layer's input
  const std::vector<float>& stored = inputs_[std::size_t(l)];
  const Eigen::Index cols = layer.matrix.cols();
  gathered_.setZero(cols, blocks ? 2 : 1);
  // Input at offset (dx, dy); nullptr when no cube is there.
  auto input_at = [&](int dx, int dy) -> const float* {
    const int s = slot({dx, dy});
    if (s < 0 || map_[std::size_t(s)] < 0) return nullptr;
    return l == 0 ? nullptr : &stored[std::size_t(s) * per_offset];
  };
  auto occupied = [&](int dx, int dy) {
    const int s = slot({dx, dy});
    return s >= 0 && map_[std::size_t(s)] >= 0;
  };
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) {
      const int o = r * k + c, dx = c - h, dy = h - r;
      if (l == 0) {  // presence (then memory, runs) input, one block: split's y block reads the mirrored offset
        for (int b = 0; b < (blocks ? 2 : 1); ++b) {
          const int x = b == 0 ? dx : -dx;
          if (!occupied(x, dy)) continue;
          gathered_(o * in, b) = 1.0f;
          for (int i = 1; i < in; ++i) gathered_(o * in + i, b) = stored[std::size_t(slot({x, dy})) * per_offset + std::size_t(i - 1)];
        }
        continue;
      }
      if (!blocks) {
        if (const float* v = input_at(dx, dy))
          for (int i = 0; i < in; ++i) gathered_(o * in + i, 0) = v[i];
        continue;
      }
      const Eigen::Index second = Eigen::Index(k) * k * in;
      if (const float* v = input_at(dx, dy))  // x' reads [x; y] at o
        for (int i = 0; i < in; ++i) gathered_(o * in + i, 0) = v[i], gathered_(second + o * in + i, 0) = v[in + i];
      // y' reads [y; x] at the mirrored offset (exact) or at o (the paper's variant)
      if (const float* v = weights_->paper_variant ? input_at(dx, dy) : input_at(-dx, dy))
        for (int i = 0; i < in; ++i) gathered_(o * in + i, 1) = v[in + i], gathered_(second + o * in + i, 1) = v[i];
    }
  product_.noalias() = layer.matrix * gathered_;
  multiply_adds_ += (long long)layer.matrix.size() * product_.cols();
  std::vector<float>& out = own_[std::size_t(l)];
  for (Eigen::Index b = 0; b < product_.cols(); ++b)
    for (int o = 0; o < layer.outputs; ++o) out[std::size_t(b * layer.outputs + o)] = std::max(0.0f, product_(o, b) + layer.bias(o));
}

Vote CubeController::decide_candidate() {
  const std::vector<float>& h = own_.back();
  const Eigen::Index channels = weights_->head.cols();
  if (weights_->blocks()) {
    const Eigen::Map<const Eigen::VectorXf> x(h.data(), channels), y(h.data() + channels, channels);
    const Eigen::Vector2f u = weights_->head * x, v = weights_->head * y;
    logits_ = {0.5f * (u(0) + v(1)) + weights_->head_bias(0), 0.5f * (u(1) + v(0)) + weights_->head_bias(1)};
    multiply_adds_ += 2 * weights_->head.size();
  } else {
    const Eigen::Map<const Eigen::VectorXf> x(h.data(), channels);
    const Eigen::Vector2f u = weights_->head * x + weights_->head_bias;
    logits_ = {u(0), u(1)};
    multiply_adds_ += weights_->head.size();
  }
  // The local view as a small ensemble: the cube (index 0) and every cube its map holds.
  std::vector<graph::Cell> cells{{0, 0}};
  for (int s = 0; s < side_ * side_; ++s)
    if (map_[std::size_t(s)] >= 0 && map_[std::size_t(s)] != id_) cells.push_back({s % side_ - window_, s / side_ - window_});
  const graph::Ensemble local(cells);
  vote_ = Vote{};
  const bool returning = no_return_ && just_moved_;
  if (!just_moved_) walk_.clear();  // another cube moved last: a new walk when this one moves
  just_moved_ = false;
  for (int d = 0; d < 2; ++d) {
    const std::optional<env::Move> m = env::legal_move(local, env::action_of(0, d), env::Connectivity::local(connectivity_radius_));
    legal_[d] = m.has_value();
    const Vote candidate{logits_[d], env::action_of(id_, d), stale_ties_ ? moved_at_ : -1};
    const bool back = (returning && m && m->to == came_from_) || (no_revisit_ && m && walk_.revisits(id_, here_ + m->to));
    if (legal_[d] && !back && !actuator_failed_ && candidate.beats(vote_)) vote_ = candidate;
  }
  return vote_;
}

void CubeController::start_consensus() {
  best_heard_ = vote_;
  best_changed_ = vote_.action >= 0;
  relay_consensus();
}

void CubeController::relay_consensus() {
  if (!best_changed_) return;
  best_changed_ = false;
  Message m;
  m.kind = Message::Kind::kConsensus;
  m.origin = id_;
  m.hops = 1;
  m.score = best_heard_.score;
  m.action = best_heard_.action;
  m.moved_at = best_heard_.moved_at;
  flood(m, -1);
}

void CubeController::send_vote(int distance) {
  if (vote_.action < 0) return;  // without a legal move the cube cannot win and need not be heard
  Message m;
  m.kind = Message::Kind::kScore;
  m.origin = id_;
  m.score = vote_.score;
  m.action = vote_.action;
  m.moved_at = vote_.moved_at;
  send_within(distance, m);
}

bool CubeController::wins_locally() const {
  if (vote_.action < 0) return false;
  return std::all_of(votes_heard_.begin(), votes_heard_.end(), [&](const Vote& v) { return vote_.beats(v); });
}

int CubeController::known_within(int radius) const {
  return int(std::count_if(routes_.begin(), routes_.end(),
                           [&](const auto& entry) { return graph::chebyshev(entry.second.offset, {0, 0}) <= radius; }));
}

std::vector<std::pair<int, int>> CubeController::routes_within(int radius) const {
  std::vector<std::pair<int, int>> out;
  for (const auto& [cube, route] : routes_)
    if (graph::chebyshev(route.offset, {0, 0}) <= radius) out.emplace_back(cube, route.hops);
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t CubeController::buffer_bytes() const {
  std::size_t n = map_.size() * sizeof(int) + std::size_t(gathered_.size() + product_.size()) * sizeof(float);
  for (const auto& v : inputs_) n += v.size() * sizeof(float);
  for (const auto& v : own_) n += v.size() * sizeof(float);
  return n;
}

}  // namespace cubeswarm::swarm
