#include "env/start_distribution.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace cubeswarm::env {

int StartDistribution::draw(Rng& rng) const {
  if (random_growth_share >= 1) return 0;
  if (random_growth_share > 0 && uniform_unit(rng) < random_growth_share) return 0;
  if (moves.size() == 1) return moves[0];
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  double u = uniform_unit(rng) * total;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    if (u < weights[k]) return moves[k];
    u -= weights[k];
  }
  for (std::size_t k = moves.size(); k-- > 0;)  // rounding left u at the top: the last weighted level
    if (weights[k] > 0) return moves[k];
  return moves.back();
}

int StartDistribution::single_perturbation() const {
  return random_growth_share <= 0 && moves.size() == 1 ? moves[0] : 0;
}

void StartDistribution::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("start distribution: " + what);
  };
  require(random_growth_share >= 0 && random_growth_share <= 1, "random_growth_share must be in [0, 1]");
  require(moves.size() == weights.size(), "one weight per perturbation level");
  double total = 0;
  for (std::size_t k = 0; k < moves.size(); ++k) {
    require(moves[k] >= 1, "perturbation levels must be at least 1 move");
    require(weights[k] >= 0, "weights must be non-negative");
    total += weights[k];
  }
  require(random_growth_share >= 1 || total > 0, "perturbed starts need a positive weight");
  require(steps_per_move >= 0, "steps_per_move must be non-negative");
}

std::string StartDistribution::to_text() const {
  std::ostringstream os;
  os << std::hexfloat << random_growth_share << ' ' << steps_per_move << ' ' << moves.size();
  for (std::size_t k = 0; k < moves.size(); ++k) os << ' ' << moves[k] << ' ' << weights[k];
  return os.str();
}

StartDistribution StartDistribution::from_text(const std::string& text) {
  std::istringstream is(text);
  StartDistribution d;
  std::string number;
  std::size_t levels = 0;
  auto read_double = [&](double& x) {
    if (!(is >> number)) return false;
    char* end = nullptr;
    x = std::strtod(number.c_str(), &end);  // (operator>> does not read hexfloat in libstdc++)
    return end == number.c_str() + number.size();
  };
  bool ok = read_double(d.random_growth_share) && bool(is >> d.steps_per_move >> levels) && levels <= 4096;
  for (std::size_t k = 0; ok && k < levels; ++k) {
    d.moves.emplace_back();
    d.weights.emplace_back();
    ok = bool(is >> d.moves.back()) && read_double(d.weights.back());
  }
  if (!ok) throw std::invalid_argument("start distribution: malformed text '" + text + "'");
  d.validate();
  return d;
}

int start_episode(Environment& episode, const StartDistribution& start, Rng& rng, bool redraw_frozen) {
  constexpr int kMaxRedraws = 1000;
  for (int attempt = 0; attempt < kMaxRedraws; ++attempt) {
    const int m = start.draw(rng);
    if (m == 0) episode.reset_random_growth(rng);
    else episode.reset_perturbed(m, rng);
    if (episode.terminated()) continue;
    if (redraw_frozen) {
      const std::vector<std::uint8_t>& legal = episode.legal_mask(Connectivity::global());
      if (std::find(legal.begin(), legal.end(), 1) == legal.end()) continue;
    }
    if (m > 0 && start.steps_per_move > 0) episode.limit_episode(start.steps_per_move * m);
    return m;
  }
  throw std::runtime_error("starts drawn for target '" + episode.target().name + "' land on the target (or have no legal move) in " +
                           std::to_string(kMaxRedraws) + " draws");
}

}  // namespace cubeswarm::env
