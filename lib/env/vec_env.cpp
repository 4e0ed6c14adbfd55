#include "env/vec_env.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

#include "env/describe.hpp"
#include "env/initial.hpp"

namespace cubeswarm::env {

VecEnv::VecEnv(Target target, int num_envs, std::uint64_t seed, int max_steps, StartDistribution start)
    : target_(std::move(target)), start_(std::move(start)) {
  if (num_envs < 1) throw std::invalid_argument("VecEnv needs at least one environment");
  start_.validate();
  for (int e = 0; e < num_envs; ++e) {
    envs_.emplace_back(target_, max_steps);
    rngs_.emplace_back(derive_seed(seed, std::uint64_t(e)));
    finals_.emplace_back(target_.cells);
  }
  returns_.assign(num_envs, 0);
  start_moves_.assign(num_envs, 0);
  masks_.assign(std::size_t(num_envs) * num_actions(), 0);
  terminated_.assign(num_envs, 0);
  truncated_.assign(num_envs, 0);
  rewards_.assign(num_envs, 0);
}

void VecEnv::set_start_distribution(StartDistribution start) {
  start.validate();
  start_ = std::move(start);
}

void VecEnv::start_episode(int e) {
  start_moves_[e] = env::start_episode(envs_[e], start_, rngs_[e], true);
  returns_[e] = 0;
}

void VecEnv::write_mask(int e) {
  const std::vector<std::uint8_t>& m = envs_[e].legal_mask(Connectivity::global());
  if (std::find(m.begin(), m.end(), std::uint8_t(1)) == m.end())
    throw std::runtime_error("environment " + std::to_string(e) + ": no legal action in configuration " +
                             describe_cells(envs_[e].ensemble().positions()));
  std::copy(m.begin(), m.end(), masks_.begin() + std::size_t(e) * num_actions());
}

void VecEnv::reset() {
  finished_.clear();
  for (int e = 0; e < num_envs(); ++e) {
    start_episode(e);
    rewards_[e] = 0;
    terminated_[e] = truncated_[e] = 0;
    write_mask(e);
  }
}

void VecEnv::step(const std::int64_t* actions) {
  finished_.clear();
  for (int e = 0; e < num_envs(); ++e) {
    Environment& env = envs_[e];
    const StepResult r = env.step(int(actions[e]));
    rewards_[e] = float(r.reward);
    terminated_[e] = r.terminated;
    truncated_[e] = r.truncated;
    returns_[e] += r.reward;
    if (r.terminated || r.truncated) {
      finals_[e] = env.ensemble();
      finished_.push_back({e, returns_[e], env.steps(), r.terminated, r.overlap, start_moves_[e]});
      start_episode(e);
    }
    write_mask(e);
  }
}

std::string VecEnv::save_state() const {
  std::ostringstream os;
  os << "cubeswarm-vecenv-v2 " << num_envs() << ' ' << num_cubes() << '\n' << start_.to_text() << '\n';
  for (int e = 0; e < num_envs(); ++e) {
    os << envs_[e].steps() << ' ' << envs_[e].max_steps() << ' ' << start_moves_[e] << ' ' << std::hexfloat
       << returns_[e] << std::defaultfloat;
    for (graph::Cell c : envs_[e].ensemble().positions()) os << ' ' << c.x << ' ' << c.y;
    os << '\n' << rngs_[e] << '\n';
  }
  return os.str();
}

void VecEnv::load_state(const std::string& text) {
  std::istringstream is(text);
  std::string tag;
  int envs = 0, cubes = 0;
  std::string start_line;
  is >> tag >> envs >> cubes;
  is.ignore(1);
  std::getline(is, start_line);
  if (!is || tag != "cubeswarm-vecenv-v2" || envs != num_envs() || cubes != num_cubes())
    throw std::invalid_argument("environment state does not match " + std::to_string(num_envs()) +
                                " environments of " + std::to_string(num_cubes()) + " cubes");
  start_ = StartDistribution::from_text(start_line);
  std::vector<graph::Cell> cells(cubes);
  for (int e = 0; e < envs; ++e) {
    int steps = 0, limit = 0;
    std::string return_text;
    is >> steps >> limit >> start_moves_[e] >> return_text;
    for (graph::Cell& c : cells) is >> c.x >> c.y;
    is >> rngs_[e];
    if (!is) throw std::invalid_argument("environment state is malformed at environment " + std::to_string(e));
    returns_[e] = std::strtod(return_text.c_str(), nullptr);
    envs_[e].resume(cells, steps, limit);
    rewards_[e] = 0;
    terminated_[e] = truncated_[e] = 0;
    write_mask(e);
  }
  finished_.clear();
}

void VecEnv::step(const std::vector<std::int64_t>& actions) {
  if (int(actions.size()) != num_envs())
    throw std::invalid_argument("VecEnv::step: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(num_envs()) + " environments");
  step(actions.data());
}

}  // namespace cubeswarm::env
