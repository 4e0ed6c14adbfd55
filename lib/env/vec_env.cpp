#include "env/vec_env.hpp"

#include <algorithm>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "env/describe.hpp"
#include "env/initial.hpp"

namespace cubeswarm::env {

VecEnv::VecEnv(Target target, int num_envs, std::uint64_t seed, int max_steps, StartDistribution start)
    : VecEnv(std::vector<Target>{std::move(target)}, num_envs, seed, max_steps, std::move(start)) {}

VecEnv::VecEnv(std::vector<Target> targets, int num_envs, std::uint64_t seed, int max_steps, StartDistribution start,
               int first_env)
    : targets_(std::move(targets)), max_steps_(max_steps), start_(std::move(start)) {
  if (num_envs < 1) throw std::invalid_argument("VecEnv needs at least one environment");
  if (targets_.empty()) throw std::invalid_argument("VecEnv needs at least one target");
  start_.validate();
  for (int e = 0; e < num_envs; ++e) {
    envs_.emplace_back(targets_[0], max_steps);
    rngs_.emplace_back(derive_seed(seed, std::uint64_t(first_env + e)));
    finals_.emplace_back(targets_[0].cells);
  }
  final_moved_.resize(num_envs);
  target_of_.assign(num_envs, 0);
  returns_.assign(num_envs, 0);
  start_moves_.assign(num_envs, 0);
  mask_offset_.assign(num_envs + 1, 0);
  terminated_.assign(num_envs, 0);
  truncated_.assign(num_envs, 0);
  loop_lengths_.assign(num_envs, 0);
  rewards_.assign(num_envs, 0);
  visited_.resize(num_envs);
}

void VecEnv::set_on_revisit(OnRevisit rule, bool memory) {
  on_revisit_ = rule;
  loops_see_memory_ = memory;
}

namespace {

bool any_legal(const std::vector<std::uint8_t>& mask) { return std::find(mask.begin(), mask.end(), 1) != mask.end(); }

}  // namespace

std::uint64_t VecEnv::loop_salt(int e) const { return loops_see_memory_ ? envs_[e].moved_salt() : 0; }

void VecEnv::set_start_distribution(StartDistribution start) {
  start.validate();
  start_ = std::move(start);
}

void VecEnv::set_shaping(RewardShaping shaping) {
  for (Environment& env : envs_) env.set_shaping(shaping);
  shaping_ = shaping;
}

void VecEnv::set_full_budget_reward(bool on) {
  for (Environment& env : envs_) env.set_full_budget_reward(on);
  full_budget_reward_ = on;
}

int VecEnv::max_cubes() const {
  return largest_target(targets_).size();
}

void VecEnv::start_episode(int e) {
  if (targets_.size() > 1) use_target(e, int(uniform_below(rngs_[e], targets_.size())));
  start_moves_[e] = env::start_episode(envs_[e], start_, rngs_[e], true);
  returns_[e] = 0;
  if (on_revisit_ != OnRevisit::kContinue) visited_[e].clear(), visited_[e].visit(envs_[e].ensemble(), 0, loop_salt(e));
}

void VecEnv::use_target(int e, int k) {
  if (k == target_of_[e]) return;
  envs_[e] = Environment(targets_[k], max_steps_);
  envs_[e].set_shaping(shaping_);
  envs_[e].set_full_budget_reward(full_budget_reward_);
  target_of_[e] = k;
}

void VecEnv::write_masks() {
  for (int e = 0; e < num_envs(); ++e) mask_offset_[e + 1] = mask_offset_[e] + std::size_t(num_actions(e));
  masks_.resize(mask_offset_.back());  // the same size every step with one target: no reallocation
  for (int e = 0; e < num_envs(); ++e) {
    const std::vector<std::uint8_t>* m = &envs_[e].legal_mask(connectivity_);
    if (!any_legal(*m)) m = &envs_[e].legal_mask(Connectivity::global());  // a start (steps end where none is left)
    if (!any_legal(*m))
      throw std::runtime_error("environment " + std::to_string(e) + ": no legal action in configuration " +
                               describe_cells(envs_[e].ensemble().positions()));
    std::copy(m->begin(), m->end(), masks_.begin() + std::ptrdiff_t(mask_offset_[e]));
  }
}

void VecEnv::reset() {
  finished_.clear();
  for (int e = 0; e < num_envs(); ++e) {
    start_episode(e);
    rewards_[e] = 0;
    terminated_[e] = truncated_[e] = loop_lengths_[e] = 0;
  }
  write_masks();
}

void VecEnv::step(const std::int64_t* actions) {
  finished_.clear();
  for (int e = 0; e < num_envs(); ++e) {
    Environment& env = envs_[e];
    const StepResult r = env.step(int(actions[e]));
    rewards_[e] = float(r.reward);
    const std::optional<int> first = on_revisit_ != OnRevisit::kContinue && !r.terminated && !r.truncated
                                         ? visited_[e].visit(env.ensemble(), env.steps(), loop_salt(e))
                                         : std::nullopt;
    loop_lengths_[e] = first ? env.steps() - *first : 0;
    const bool loop_terminates = first && on_revisit_ == OnRevisit::kTerminate;
    // A local check left no legal action: evaluation's stuck episode, a failure.
    const bool stuck = !r.terminated && !r.truncated && !first && !connectivity_.is_global() &&
                       !any_legal(env.legal_mask(connectivity_));
    terminated_[e] = r.terminated || loop_terminates || stuck;
    truncated_[e] = r.truncated || (first && !loop_terminates);
    returns_[e] += r.reward;
    if (terminated_[e] || truncated_[e]) {
      finals_[e] = env.ensemble();
      final_moved_[e] = env.moved();
      finished_.push_back({e, returns_[e], env.steps(), r.terminated, first.has_value(), r.overlap, start_moves_[e]});
      start_episode(e);
    }
  }
  write_masks();
}

std::string VecEnv::save_state() const {
  std::ostringstream os;
  os << "cubeswarm-vecenv-v5 " << num_envs() << ' ' << targets_.size() << ' ' << max_cubes() << '\n'
     << start_.to_text() << '\n';
  for (int e = 0; e < num_envs(); ++e) {
    os << target_of_[e] << ' ' << envs_[e].steps() << ' ' << envs_[e].max_steps() << ' ' << start_moves_[e] << ' ' << std::hexfloat
       << returns_[e] << std::defaultfloat;
    for (graph::Cell c : envs_[e].ensemble().positions()) os << ' ' << c.x << ' ' << c.y;
    os << "\nmoved ";
    for (std::uint8_t m : envs_[e].moved()) os << char('0' + m);
    os << '\n' << rngs_[e] << '\n';
    visited_[e].write(os);
    os << '\n';
  }
  return os.str();
}

void VecEnv::load_state(const std::string& text) {
  std::istringstream is(text);
  std::string tag;
  int envs = 0, cubes = 0;
  std::size_t num_targets = 1;
  std::string start_line;
  is >> tag >> envs;
  const bool v2 = tag == "cubeswarm-vecenv-v2";  // one target, no target per environment
  const bool v5 = tag == "cubeswarm-vecenv-v5";  // with the cubes' moved flags
  const bool v4 = v5 || tag == "cubeswarm-vecenv-v4";  // with the visited configurations
  if (!v2) is >> num_targets;
  is >> cubes;
  is.ignore(1);
  std::getline(is, start_line);
  if (!is || !(v2 || v4 || tag == "cubeswarm-vecenv-v3") || envs != num_envs() || num_targets != targets_.size() ||
      cubes != max_cubes())
    throw std::invalid_argument("environment state does not match " + std::to_string(num_envs()) +
                                " environments of " + std::to_string(targets_.size()) + " target(s) of up to " +
                                std::to_string(max_cubes()) + " cubes");
  start_ = StartDistribution::from_text(start_line);
  for (int e = 0; e < envs; ++e) {
    int k = 0, steps = 0, limit = 0;
    std::string return_text;
    if (!v2) is >> k;
    if (!is || k < 0 || k >= int(targets_.size()))
      throw std::invalid_argument("environment state is malformed at environment " + std::to_string(e));
    is >> steps >> limit >> start_moves_[e] >> return_text;
    std::vector<graph::Cell> cells(targets_[k].size());
    for (graph::Cell& c : cells) is >> c.x >> c.y;
    std::vector<std::uint8_t> moved;  // before v5: not known, none counts as moved
    if (v5) {
      std::string label, flags;
      is >> label >> flags;
      if (label != "moved" || flags.size() != cells.size() || flags.find_first_not_of("01") != std::string::npos)
        throw std::invalid_argument("environment state is malformed at environment " + std::to_string(e) +
                                    " (moved flags)");
      for (char f : flags) moved.push_back(std::uint8_t(f - '0'));
    }
    is >> rngs_[e];
    if (v4) visited_[e].read(is);
    if (!is) throw std::invalid_argument("environment state is malformed at environment " + std::to_string(e));
    returns_[e] = std::strtod(return_text.c_str(), nullptr);
    use_target(e, k);  // shaped as before the checkpoint (a resumed multi-size run once lost it here)
    envs_[e].resume(cells, steps, limit, moved);
    if (!v4) {  // an earlier format: the episode's configurations before this one are not known
      visited_[e].clear();
      if (on_revisit_ != OnRevisit::kContinue) visited_[e].visit(envs_[e].ensemble(), steps, loop_salt(e));
    }
    rewards_[e] = 0;
    terminated_[e] = truncated_[e] = loop_lengths_[e] = 0;
  }
  write_masks();
  finished_.clear();
}

void VecEnv::step(const std::vector<std::int64_t>& actions) {
  if (int(actions.size()) != num_envs())
    throw std::invalid_argument("VecEnv::step: " + std::to_string(actions.size()) + " actions for " +
                                std::to_string(num_envs()) + " environments");
  step(actions.data());
}

}  // namespace cubeswarm::env
