#include "ppo/start_curriculum.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cubeswarm::ppo {

StartCurriculum::StartCurriculum(const CurriculumSettings& settings) : settings_(settings) {
  if (settings.max_moves < 1 || settings.window < 1 || settings.floor <= 0 || settings.random_min < 0 ||
      settings.random_max > 1 || settings.random_min > settings.random_max || settings.steps_per_move < 0)
    throw std::invalid_argument(
        "curriculum: need max_moves ≥ 1, window ≥ 1, floor > 0, 0 ≤ random_min ≤ random_max ≤ 1, steps_per_move ≥ 0");
  for (int m = 1; m < settings.max_moves; m *= 2) levels_.push_back(m);
  levels_.push_back(settings.max_moves);
  windows_.resize(levels_.size());
}

double StartCurriculum::Window::rate(int window) const {
  if (outcomes.empty()) return std::nan("");
  return double(std::count(outcomes.begin(), outcomes.end(), 1)) / double(window);
}

void StartCurriculum::push(Window& w, bool success) const {
  if (int(w.outcomes.size()) < settings_.window) {
    w.outcomes.push_back(success);
  } else {
    w.outcomes[w.next] = success;
    w.next = (w.next + 1) % settings_.window;
  }
}

void StartCurriculum::record(int start_moves, bool success) {
  if (start_moves == 0) return push(random_growth_, success);
  const auto it = std::find(levels_.begin(), levels_.end(), start_moves);
  if (it != levels_.end()) push(windows_[it - levels_.begin()], success);
}

double StartCurriculum::level_success(int k) const {
  const double p = windows_.at(k).rate(settings_.window);
  return std::isnan(p) ? 0 : p;
}

bool StartCurriculum::level_played(int k) const { return !windows_.at(k).outcomes.empty(); }

double StartCurriculum::random_growth_success() const { return random_growth_.rate(settings_.window); }

env::StartDistribution StartCurriculum::distribution() const {
  env::StartDistribution d;
  d.moves = levels_;
  d.steps_per_move = settings_.steps_per_move;
  double previous = 1, mean = 0;
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const double p = level_success(int(k));
    d.weights.push_back(settings_.gated ? previous * (settings_.floor + 1 - p) : settings_.floor + previous * (1 - p));
    previous = p;
    mean += p / double(levels_.size());
  }
  d.random_growth_share = mean > 0 ? settings_.random_min + (settings_.random_max - settings_.random_min) * mean : 0;
  return d;
}

std::string StartCurriculum::save_state() const {
  std::ostringstream os;
  os << "cubeswarm-curriculum-v1 " << levels_.size() << ' ' << settings_.window << '\n';
  auto write = [&](const Window& w) {
    os << w.next << ' ' << w.outcomes.size() << ' ';
    for (char c : w.outcomes) os << int(c);
    os << '\n';
  };
  for (const Window& w : windows_) write(w);
  write(random_growth_);
  return os.str();
}

void StartCurriculum::load_state(const std::string& text) {
  std::istringstream is(text);
  std::string tag;
  std::size_t levels = 0;
  int window = 0;
  is >> tag >> levels >> window;
  if (!is || tag != "cubeswarm-curriculum-v1" || levels != levels_.size() || window != settings_.window)
    throw std::invalid_argument("curriculum state does not match " + std::to_string(levels_.size()) +
                                " levels with window " + std::to_string(settings_.window));
  auto read = [&](Window& w) {
    std::size_t size = 0;
    std::string bits;
    is >> w.next >> size;
    if (size > 0) is >> bits;
    if (!is || size > std::size_t(window) || bits.size() != size || w.next < 0 || w.next >= window ||
        bits.find_first_not_of("01") != std::string::npos)
      throw std::invalid_argument("curriculum state is malformed");
    w.outcomes.assign(bits.begin(), bits.end());
    for (char& c : w.outcomes) c = char(c - '0');
  };
  for (Window& w : windows_) read(w);
  read(random_growth_);
}

}  // namespace cubeswarm::ppo
