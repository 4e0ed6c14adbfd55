#include "ppo/success_replay.hpp"

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace cubeswarm::ppo {

SuccessReplay::SuccessReplay(int num_envs, int capacity, float gamma)
    : capacity_(capacity), gamma_(gamma), open_(std::size_t(num_envs)) {
  if (num_envs < 1 || capacity < 1) throw std::invalid_argument("SuccessReplay: needs environments and capacity");
}

void SuccessReplay::record(const RolloutBuffer& buffer, const std::vector<env::EpisodeStats>& finished,
                           const std::vector<int>& finished_steps) {
  if (buffer.n_envs() != int(open_.size()))
    throw std::invalid_argument("SuccessReplay: the buffer holds " + std::to_string(buffer.n_envs()) +
                                " environments, the replay " + std::to_string(open_.size()));
  const int per_cube = buffer.actions_per_cube();
  std::size_t next = 0;  // the next finished episode (they are in step order)
  for (int step = 0; step < buffer.n_steps(); ++step) {
    for (int e = 0; e < buffer.n_envs(); ++e) {
      const int i = buffer.index(step, e), n = buffer.num_cubes(i);
      open_[e].push_back({{buffer.positions(i), buffer.positions(i) + n},
                          {buffer.moved(i), buffer.moved(i) + n},
                          {buffer.mask(i), buffer.mask(i) + per_cube * n},
                          buffer.actions[i],
                          buffer.rewards[i]});
    }
    for (; next < finished.size() && finished_steps[next] == step; ++next) {
      std::vector<State>& episode = open_[std::size_t(finished[next].env)];
      if (finished[next].success) {
        float later = 0;
        for (auto s = episode.rbegin(); s != episode.rend(); ++s) later = s->return_ += gamma_ * later;
        for (State& s : episode) states_.push_back(std::move(s));
        while (int(states_.size()) > capacity_) states_.pop_front();
      }
      episode.clear();
    }
  }
}

namespace {

static_assert(std::is_trivially_copyable_v<graph::Cell>);

template <class T>
void put(std::string& out, const T* data, std::size_t count) {
  out.append(reinterpret_cast<const char*>(data), count * sizeof(T));
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  void get(T* data, std::size_t count) {
    if (count * sizeof(T) > bytes_.size() - at_) throw std::runtime_error("self-imitation replay: truncated state");
    std::memcpy(static_cast<void*>(data), bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
  }
  std::uint64_t count() {
    std::uint64_t n = 0;
    get(&n, 1);
    if (n > bytes_.size()) throw std::runtime_error("self-imitation replay: a count past the end");
    return n;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace

std::string SuccessReplay::save_state() const {
  std::string out;
  auto put_count = [&](std::uint64_t n) { put(out, &n, 1); };
  auto put_state = [&](const State& s) {
    put_count(s.positions.size());
    put(out, s.positions.data(), s.positions.size());
    put(out, s.moved.data(), s.moved.size());
    put_count(s.mask.size());
    put(out, s.mask.data(), s.mask.size());
    put(out, &s.action, 1);
    put(out, &s.return_, 1);
  };
  put_count(open_.size());
  for (const std::vector<State>& episode : open_) {
    put_count(episode.size());
    for (const State& s : episode) put_state(s);
  }
  put_count(states_.size());
  for (const State& s : states_) put_state(s);
  return out;
}

void SuccessReplay::load_state(const std::string& bytes) {
  for (std::vector<State>& episode : open_) episode.clear();
  states_.clear();
  if (bytes.empty()) return;
  Reader in(bytes);
  auto get_state = [&] {
    State s;
    s.positions.resize(in.count());
    in.get(s.positions.data(), s.positions.size());
    s.moved.resize(s.positions.size());
    in.get(s.moved.data(), s.moved.size());
    s.mask.resize(in.count());
    in.get(s.mask.data(), s.mask.size());
    in.get(&s.action, 1);
    in.get(&s.return_, 1);
    return s;
  };
  if (in.count() != open_.size()) throw std::runtime_error("self-imitation replay: saved for another number of environments");
  for (std::vector<State>& episode : open_)
    for (std::uint64_t k = in.count(); k > 0; --k) episode.push_back(get_state());
  for (std::uint64_t k = in.count(); k > 0; --k) states_.push_back(get_state());
  if (!in.done()) throw std::runtime_error("self-imitation replay: bytes after the end");
}

}  // namespace cubeswarm::ppo
