#include "swarm/async_swarm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include "env/moves.hpp"
#include "env/overlap.hpp"
#include "env/random.hpp"
#include "swarm/sync_swarm.hpp"

namespace cubeswarm::swarm {
namespace {

constexpr std::size_t kLockMessageBytes = 8 + 2 + 4;  // header, displacement, lease
constexpr double kResendAfter = 2;

enum class EventKind { kWake, kRequestArrives, kGrantArrives, kDenyArrives, kReleaseArrives, kTimeout, kMoveEnds };

struct Event {
  double time;
  long long order;  // ties in time: first scheduled first (a deterministic order)
  EventKind kind;
  int cube;         // the cube the event happens at
  int other;        // the cube that sent the message, or −1
  long long transaction;
  bool operator>(const Event& o) const { return time != o.time ? time > o.time : order > o.order; }
};

struct CubeState {
  bool failed = false;
  long long transaction = -1;  // its own, running
  int locked_by = -1;
  double lock_until = 0;
};

struct Transaction {
  long long id = 0;
  int cube = 0;
  double started = 0, lease = 0;
  std::vector<int> region, granted;
  int replies = 0;
  bool over = false;
};

class Episode {
 public:
  Episode(const ControllerWeights& weights, const env::Target& target, const SwarmRunConfig& config, const AsyncConfig& async,
          std::vector<graph::Cell> start, std::uint64_t seed)
      : async_(async), loss_(config.swarm.loss), record_paths_(config.record_paths), target_(target), ensemble_(start), overlap_(target.cells), rng_(seed),
        swarm_(weights, lock_config(weights, config.swarm)) {
    overlap_.reset(ensemble_.positions());
    if (record_paths_) result_.path.push_back(ensemble_.positions());
    lock_radius_ = swarm_.config().lock_radius;
    const int n = ensemble_.size();
    cubes_.resize(std::size_t(n));
    std::vector<char> failed(std::size_t(n), 0);
    for (int k = 0; k < std::min(async.failed_cubes, n); ++k) {
      int c;
      do c = int(env::uniform_below(rng_, std::uint64_t(n)));
      while (failed[std::size_t(c)]);
      failed[std::size_t(c)] = 1, cubes_[std::size_t(c)].failed = true;
    }
    swarm_.set_failed(failed);
    const int max_steps = config.max_steps > 0 ? config.max_steps : target.max_steps;
    time_limit_ = max_steps * async.time_per_step;
  }

  static SwarmConfig lock_config(const ControllerWeights& weights, SwarmConfig c) {
    c.voting = Voting::kLocal;
    c.gate = -1;
    c.loss = 0;  // the recomputation's retransmissions are not what this mode measures; its messages are charged as sent
    if (c.connectivity_radius < 0) c.connectivity_radius = weights.receptive_radius();
    c.lock_radius = std::max(local_vote_distance(c.connectivity_radius), c.vote_distance) + weights.receptive_radius() + 1;
    return c;
  }

  AsyncEpisode run() {
    result_.success = overlap_.value() == ensemble_.size();
    if (result_.success) return result_;
    recompute(0);
    for (int c = 0; c < ensemble_.size(); ++c) schedule_wake(c, 0);
    while (!events_.empty() && !result_.success) {
      const Event e = events_.top();
      events_.pop();
      if (e.time > time_limit_) break;
      handle(e);
    }
    result_.time = result_.success ? result_.time : time_limit_;
    return result_;
  }

 private:
  void push(double time, EventKind kind, int cube, int other, long long transaction) {
    events_.push({time, order_++, kind, cube, other, transaction});
  }
  void schedule_wake(int cube, double now) {
    push(now - std::log(1 - env::uniform_unit(rng_)) / async_.wake_rate, EventKind::kWake, cube, -1, -1);
  }
  double hop_time() { return 1 - async_.jitter * std::log(1 - env::uniform_unit(rng_)); }

  // A routed message of `hops` faces: its arrival time, or NaN when a hop lost it for good.
  double send(int hops, double now) {
    double t = now;
    for (int h = 0; h < hops; ++h) {
      int attempt = 0;
      for (;; ++attempt) {
        ++result_.messages;
        result_.bytes += (long long)kLockMessageBytes;
        if (!(loss_ > 0 && env::uniform_unit(rng_) < loss_)) break;
        if (attempt == async_.retries) {
          ++result_.lost_for_good;
          return std::numeric_limits<double>::quiet_NaN();
        }
        t += kResendAfter;
      }
      t += hop_time();
    }
    return t;
  }
  void message(int from, int to, EventKind kind, long long transaction, double now) {
    const double at = send(hops_[std::size_t(from)][std::size_t(to)], now);
    if (!std::isnan(at)) push(at, kind, to, from, transaction);
  }

  // Every cube recomputes after a move (or at the start): the synchronous decision of local voting,
  // its messages charged; the new scores count once its rounds have passed.
  void recompute(double now) {
    const Decision d = swarm_.decide(ensemble_);
    result_.messages += d.traffic.messages;
    result_.bytes += d.traffic.bytes;
    winners_.assign(std::size_t(ensemble_.size()), 0);
    for (int a : d.actions) winners_[std::size_t(env::cube_of(a))] = 1;
    actions_ = d.actions;
    double wave = 0;
    for (long long r = 0; r < d.traffic.rounds; ++r) wave += hop_time();
    scores_valid_from_ = now + wave;
    hops_.assign(std::size_t(ensemble_.size()), {});
    for (int c = 0; c < ensemble_.size(); ++c) {
      hops_[std::size_t(c)].assign(std::size_t(ensemble_.size()), -1);
      for (const auto& [other, hops] : swarm_.cubes()[std::size_t(c)].routes_within(lock_radius_)) hops_[std::size_t(c)][std::size_t(other)] = hops;
    }
  }

  int action_of_winner(int cube) const {
    for (int a : actions_)
      if (env::cube_of(a) == cube) return a;
    return -1;
  }

  void handle(const Event& e) {
    CubeState& cube = cubes_[std::size_t(e.cube)];
    switch (e.kind) {
      case EventKind::kWake: {
        ++result_.wakes;
        schedule_wake(e.cube, e.time);
        const bool locked = cube.locked_by >= 0 && cube.locked_by != e.cube && cube.lock_until > e.time;
        if (cube.failed || cube.transaction >= 0 || locked || e.time < scores_valid_from_ || !winners_[std::size_t(e.cube)]) return;
        begin(e.cube, e.time);
        return;
      }
      case EventKind::kRequestArrives: {
        const bool busy = cube.transaction >= 0 || (cube.locked_by >= 0 && cube.locked_by != e.other && cube.lock_until > e.time);
        if (busy) return message(e.cube, e.other, EventKind::kDenyArrives, e.transaction, e.time);
        cube.locked_by = e.other;
        cube.lock_until = e.time + transactions_[std::size_t(e.transaction)].lease;
        return message(e.cube, e.other, EventKind::kGrantArrives, e.transaction, e.time);
      }
      case EventKind::kReleaseArrives:
        if (cube.locked_by == e.other) cube.locked_by = -1;
        return;
      case EventKind::kGrantArrives:
      case EventKind::kDenyArrives: {
        Transaction& t = transactions_[std::size_t(e.transaction)];
        if (e.kind == EventKind::kGrantArrives) {
          if (t.over) return message(e.cube, e.other, EventKind::kReleaseArrives, t.id, e.time);  // too late
          t.granted.push_back(e.other);
        } else if (!t.over) {
          return end(t, e.time, true);
        }
        if (!t.over && ++t.replies == int(t.region.size())) decide_and_move(t, e.time);
        return;
      }
      case EventKind::kTimeout: {
        Transaction& t = transactions_[std::size_t(e.transaction)];
        if (!t.over) end(t, e.time, true);
        return;
      }
      case EventKind::kMoveEnds: {
        Transaction& t = transactions_[std::size_t(e.transaction)];
        end(t, e.time, false);
        if (overlap_.value() == ensemble_.size()) result_.success = true, result_.time = e.time;
        return;
      }
    }
  }

  void begin(int c, double now) {
    Transaction t;
    t.id = (long long)transactions_.size();
    t.cube = c;
    t.started = now;
    for (int other = 0; other < ensemble_.size(); ++other)
      if (other != c && hops_[std::size_t(c)][std::size_t(other)] >= 0) t.region.push_back(other);
    int longest = 0;
    for (int other : t.region) longest = std::max(longest, hops_[std::size_t(c)][std::size_t(other)]);
    // Replies normally return within 2·longest hops of 1 + jitter; the timeout allows twice that, the
    // lease the timeout plus the move and a margin.
    const double wait = 4 * longest * (1 + async_.jitter) + 4;
    t.lease = wait + 4;
    transactions_.push_back(t);
    cubes_[std::size_t(c)].transaction = t.id;
    ++result_.transactions;
    for (int other : t.region) message(c, other, EventKind::kRequestArrives, t.id, now);
    push(now + wait, EventKind::kTimeout, c, -1, t.id);
    if (t.region.empty()) decide_and_move(transactions_.back(), now);
  }

  void decide_and_move(Transaction& t, double now) {
    const int action = winners_[std::size_t(t.cube)] && now >= scores_valid_from_ ? action_of_winner(t.cube) : -1;
    if (action < 0 || now + 1 > t.started + t.lease) return end(t, now, true);
    t.over = true;
    const std::optional<env::Move> move = env::legal_move(ensemble_, action, env::Connectivity::global());
    if (!move) {
      ++result_.globally_illegal;
      return end(t, now, true);
    }
    const std::vector<graph::Cell> print = move_footprint(ensemble_, *move);
    for (const auto& [until, other] : moving_)
      if (until > now && footprints_meet(print, other)) ++result_.collisions;
    moving_.erase(std::remove_if(moving_.begin(), moving_.end(), [&](const auto& m) { return m.first <= now; }), moving_.end());
    moving_.emplace_back(now + 1, print);
    env::apply(ensemble_, *move);
    overlap_.move(move->from, move->to);
    swarm_.moved(move->cube, move->to - move->from);
    ++result_.moves;
    if (record_paths_) result_.path.push_back(ensemble_.positions());
    recompute(now + 1);
    push(now + 1, EventKind::kMoveEnds, t.cube, -1, t.id);
  }

  // Gives up (aborted) or finishes a transaction: releases every lock granted.
  void end(Transaction& t, double now, bool aborted) {
    if (aborted) ++result_.aborted;
    t.over = true;
    for (int other : t.granted) message(t.cube, other, EventKind::kReleaseArrives, t.id, now);
    t.granted.clear();
    cubes_[std::size_t(t.cube)].transaction = -1;
  }

  const AsyncConfig& async_;
  double loss_;
  bool record_paths_;
  const env::Target& target_;
  graph::Ensemble ensemble_;
  env::OverlapTracker overlap_;
  env::Rng rng_;
  SyncSwarm swarm_;
  int lock_radius_ = 0;
  double time_limit_ = 0, scores_valid_from_ = 0;
  std::vector<CubeState> cubes_;
  std::vector<Transaction> transactions_;
  std::vector<char> winners_;
  std::vector<int> actions_;
  std::vector<std::vector<int>> hops_;  // [cube][other]: route hops within the lock region, −1 outside
  std::vector<std::pair<double, std::vector<graph::Cell>>> moving_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> events_;
  long long order_ = 0;
  AsyncEpisode result_;
};

}  // namespace

AsyncSummary run_async_swarm(const ControllerWeights& weights, const env::Target& target, const SwarmRunConfig& config,
                             const AsyncConfig& async) {
  if (config.episodes <= 0) throw std::invalid_argument("swarm: at least one episode");
  if (!(async.wake_rate > 0) || async.jitter < 0 || async.retries < 0 || async.failed_cubes < 0 || !(async.time_per_step > 0))
    throw std::invalid_argument("asynchronous swarm: wake rate and time per step must be positive, jitter, retries and failed cubes >= 0");
  AsyncSummary s;
  s.num_cubes = target.size();
  s.episodes = config.episodes;
  s.async = async;
  s.config = config;
  s.lock_radius = Episode::lock_config(weights, config.swarm).lock_radius;
  int counted = 0, successes = 0;
  long long moves = 0, messages = 0, bytes = 0;
  for (int i = 0; i < config.episodes; ++i) {
    const std::vector<graph::Cell> start = eval_start(target, config.seed, i);
    if (frozen(graph::Ensemble(start))) continue;  // as eval: counted apart (never above 11 cubes here)
    Episode episode(weights, target, config, async, start, env::derive_seed(config.seed ^ 0xa5a5a5a5ULL, std::uint64_t(i)));
    const AsyncEpisode e = episode.run();
    ++counted;
    s.wakes += e.wakes, s.transactions += e.transactions, s.aborted += e.aborted, s.lost_for_good += e.lost_for_good;
    s.collisions += e.collisions, s.globally_illegal_moves += e.globally_illegal;
    moves += e.moves, messages += e.messages, bytes += e.bytes;
    if (e.success) {
      ++successes;
      s.moves_per_cube += double(e.moves) / s.num_cubes;
      s.time_per_cube += e.time / s.num_cubes;
    }
    s.results.push_back(e);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.success_rate = counted ? double(successes) / counted : nan;
  s.moves_per_cube = successes ? s.moves_per_cube / successes : nan;
  s.time_per_cube = successes ? s.time_per_cube / successes : nan;
  s.messages_per_cube_per_move = moves ? double(messages) / (double(moves) * s.num_cubes) : nan;
  s.bytes_per_cube_per_move = moves ? double(bytes) / (double(moves) * s.num_cubes) : nan;
  return s;
}

nlohmann::json to_json(const AsyncSummary& s) {
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"success_rate", number(s.success_rate)},
          {"moves_per_cube", number(s.moves_per_cube)},
          {"time_per_cube", number(s.time_per_cube)},
          {"messages_per_cube_per_move", number(s.messages_per_cube_per_move)},
          {"bytes_per_cube_per_move", number(s.bytes_per_cube_per_move)},
          {"collisions", s.collisions},
          {"globally_illegal_moves", s.globally_illegal_moves},
          {"cube_steps", s.wakes},
          {"transactions", s.transactions},
          {"aborted_transactions", s.aborted},
          {"messages_lost_for_good", s.lost_for_good},
          {"episodes", s.episodes},
          {"cubes", s.num_cubes},
          {"lock_radius", s.lock_radius},
          {"voting", "local"},
          {"async", true},
          {"loss", s.config.swarm.loss},
          {"wake_rate", s.async.wake_rate},
          {"jitter", s.async.jitter},
          {"retries", s.async.retries},
          {"failed_cubes", s.async.failed_cubes},
          {"seed", s.config.seed}};
}

}  // namespace cubeswarm::swarm
