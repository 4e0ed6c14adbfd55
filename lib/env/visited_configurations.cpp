#include "env/visited_configurations.hpp"

#include <algorithm>
#include <numeric>

namespace cubeswarm::env {
namespace {

std::uint64_t mix(std::uint64_t z) {  // splitmix64's finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t VisitedConfigurations::hash(const std::vector<graph::Cell>& positions, std::uint64_t salt, int cube,
                                          graph::Cell to) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  if (salt) h = mix(h ^ salt);  // salt 0: configurations hash as they always did
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const graph::Cell c = int(k) == cube ? to : positions[k];
    h = mix(h ^ (std::uint64_t(std::uint32_t(c.x)) << 32 | std::uint32_t(c.y)));
    if (c.z != 0) h = mix(h ^ std::uint32_t(c.z));  // 2D configurations hash as they always did
  }
  return h ? h : 1;  // 0 marks an empty slot
}

std::optional<int> VisitedConfigurations::visit(const graph::Ensemble& ensemble, int move, std::uint64_t salt) {
  return place(hash(ensemble.positions(), salt, -1, {}), move);
}

bool VisitedConfigurations::contains_after(const graph::Ensemble& ensemble, int cube, graph::Cell to,
                                           std::uint64_t salt) const {
  const std::uint64_t h = hash(ensemble.positions(), salt, cube, to);
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = h & mask; slots_[i].hash; i = (i + 1) & mask)
    if (slots_[i].hash == h) return true;
  return false;
}

std::optional<int> VisitedConfigurations::place(std::uint64_t hash, int move) {
  if (2 * (size_ + 1) > slots_.size()) {  // load factor at most 1/2; doubling, so rarely
    std::vector<Slot> old(2 * slots_.size());
    old.swap(slots_);
    size_ = 0;
    for (const Slot& s : old)
      if (s.hash) place(s.hash, s.move);
  }
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = hash & mask;; i = (i + 1) & mask) {
    if (slots_[i].hash == hash) return slots_[i].move;
    if (slots_[i].hash == 0) {
      slots_[i] = {hash, move};
      ++size_;
      return std::nullopt;
    }
  }
}

void VisitedConfigurations::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});  // keeps the table: no fresh memory every episode
  size_ = 0;
}

void VisitedConfigurations::write(std::ostream& os) const {
  os << size_;
  for (const Slot& s : slots_)
    if (s.hash) os << ' ' << s.hash << ' ' << s.move;
}

void VisitedConfigurations::read(std::istream& is) {
  clear();
  std::size_t count = 0;
  is >> count;
  for (std::size_t k = 0; k < count && is; ++k) {
    std::uint64_t hash = 0;
    int move = 0;
    is >> hash >> move;
    if (hash == 0) is.setstate(std::ios::failbit);
    if (is) place(hash, move);
  }
}

MoveRecency::MoveRecency(int cubes) : last_moved_(std::size_t(cubes), -1), order_(std::size_t(cubes)) {
  std::iota(order_.begin(), order_.end(), 0);
}

void MoveRecency::moved(int cube, int move) {
  last_moved_[std::size_t(cube)] = move;
  order_.erase(std::find(order_.begin(), order_.end(), cube));
  // Among cubes of the same move the index decides, as it does between their votes.
  auto at = order_.end();
  while (at != order_.begin() && last_moved_[std::size_t(*(at - 1))] == move && *(at - 1) > cube) --at;
  order_.insert(at, cube);
}

std::uint64_t MoveRecency::order_hash_after(int cube) const {
  std::uint64_t h = 0x6a09e667f3bcc909ULL;
  int previous = -1;
  for (int c : order_) {
    if (c == cube) continue;  // it moves to the end, a move of its own
    const bool with_previous = previous >= 0 && last_moved_[std::size_t(c)] == last_moved_[std::size_t(previous)];
    h = mix(h ^ (std::uint64_t(c) << 1 | std::uint64_t(with_previous)));
    previous = c;
  }
  if (cube >= 0) h = mix(h ^ std::uint64_t(cube) << 1);
  return h ? h : 1;
}

void CubeWalk::moved(int cube, graph::Cell from, graph::Cell to) {
  if (cube != cube_) cube_ = cube, cells_.assign(1, from);
  cells_.push_back(to);
}

void CubeWalk::clear() {
  cube_ = -1;
  cells_.clear();  // keeps the capacity: a walk round 1000 cubes holds thousands of cells
}

bool CubeWalk::revisits(int cube, graph::Cell cell) const {
  return cube == cube_ && std::find(cells_.begin(), cells_.end(), cell) != cells_.end();
}

std::uint64_t CubeWalk::hash() const {
  if (cube_ < 0) return 0;
  std::uint64_t h = mix(0xbb67ae8584caa73bULL ^ std::uint64_t(cube_));
  // A sum over the cells, so that the set and not the order counts; a cell held twice (only without the
  // rule) counts once per visit, which can only delay a loop's detection.
  for (const graph::Cell& c : cells_) h += mix(mix(std::uint64_t(std::uint32_t(c.x)) << 32 | std::uint32_t(c.y)) ^ std::uint32_t(c.z));
  return h ? h : 1;
}

}  // namespace cubeswarm::env
