// cubeswarm train: masked PPO for one target (SPEC §6), writing the model and its training record.
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/local_ranks.hpp"
#include "cubeswarm/model_options.hpp"
#include "ppo/config.hpp"
#include "ppo/gloo_communicator.hpp"
#include "ppo/trainer.hpp"

namespace cubeswarm {
namespace {

// An integer environment variable, or nullopt when it is not set.
std::optional<long long> integer_variable(const char* name) {
  const char* text = std::getenv(name);
  if (!text) return std::nullopt;
  char* end = nullptr;
  const long long value = std::strtoll(text, &end, 10);
  if (*text == '\0' || *end != '\0') throw cli::UsageError(std::string(name) + " must be an integer, got '" + text + "'");
  return value;
}

// This process's place in a data-parallel run: the options, else torchrun's variables (RANK, WORLD_SIZE,
// MASTER_ADDR, MASTER_PORT), else Slurm's (SLURM_PROCID, SLURM_NTASKS: srun -n R starts R ranks); none
// of them: a single process.
ppo::RankAddress rank_address(const cli::ArgParser& args) {
  ppo::RankAddress address;
  std::optional<long long> rank = integer_variable("RANK"), world = integer_variable("WORLD_SIZE");
  if (!world) rank = integer_variable("SLURM_PROCID"), world = integer_variable("SLURM_NTASKS");
  if (args.has("rank")) rank = args.get_int("rank");
  if (args.has("world-size")) world = args.get_int("world-size");
  address.world_size = int(world.value_or(1));
  address.rank = int(rank.value_or(0));
  if (address.world_size < 1 || address.rank < 0 || address.rank >= address.world_size)
    throw cli::UsageError("rank " + std::to_string(address.rank) + " does not exist among " +
                          std::to_string(address.world_size) + " ranks (--rank, --world-size)");
  if (const char* addr = std::getenv("MASTER_ADDR")) address.master_addr = addr;
  if (args.has("master-addr")) address.master_addr = args.get("master-addr");
  else if (!std::getenv("MASTER_ADDR") && address.world_size > 1 && integer_variable("SLURM_NNODES").value_or(1) > 1)
    throw cli::UsageError("ranks on several hosts need rank 0's host in --master-addr or MASTER_ADDR, e.g. "
                          "MASTER_ADDR=$(scontrol show hostnames \"$SLURM_JOB_NODELIST\" | head -n 1)");
  address.master_port = int(integer_variable("MASTER_PORT").value_or(address.master_port));
  if (args.has("master-port")) address.master_port = int(args.get_int("master-port"));
  if (address.master_port < 1 || address.master_port > 65535)
    throw cli::UsageError("--master-port must be in 1..65535, got " + std::to_string(address.master_port));
  address.timeout_seconds = args.get_double("rank-timeout");
  if (!(address.timeout_seconds > 0)) throw cli::UsageError("--rank-timeout must be positive");
  return address;
}

// train's arguments without --ranks (and its value), for the ranks it starts.
std::vector<std::string> arguments_without_ranks(int argc, char** argv) {
  std::vector<std::string> kept;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--ranks") ++i;
    else if (arg.rfind("--ranks=", 0) != 0) kept.push_back(arg);
  }
  return kept;
}

int run_train(int argc, char** argv) {
  cli::ArgParser args(
      "train",
      "Trains a policy with masked PPO (defaults: sb3-contrib MaskablePPO's, SPEC §6) and writes into --out:\n"
      "model/ (model.pt + model.json), the resolved config.json, metrics.csv (one row per update; `cubeswarm\n"
      "figures --curve DIR` draws curve.svg from it) and checkpoints/. Options override --config, which overrides\n"
      "the defaults. Progress goes to stderr.",
      [] {
        std::vector<cli::Option> options = {
            {"config", "FILE.json", "training config (keys as in DIR/config.json of a previous run)"},
            {"target", "NAME|FILE", "built-in target, line:N, rect:WxH, SHAPE*k, a shape file, or line:A-B (every episode draws a size)", "line"},
            {"swarm", "NAME", "swarm model: pivot2d (SPEC's pivoting cubes) or slide2d (sliding squares; family cnn); default: the config's, else pivot2d"}};
        for (cli::Option& o : cli::model_options(ppo::TrainConfig{}.model)) options.push_back(o);
        for (cli::Option& o : std::vector<cli::Option>{
       {"path", "graph|dense", "forward on the graph (message passing) or the dense conv2d reference"},
       {"steps", "N", "environment steps (0 = the target's budget)"},
       {"episode", "N", "episode step limit S_max (0 = the target's)"},
       {"envs", "N", "environments stepped together"},
       {"seed", "S", "random seed"},
       {"threads", "N", "intra-op threads"},
       {"n-steps", "N", "rollout length per environment (steps per update = n-steps × envs)"},
       {"end-loops", "on|off", "a training episode that returns to a configuration it had ends there as a failure (as eval --end-loops counts it)"},
       {"mask-radius", "global|model|R", "connectivity check of the training masks: global (SPEC §6), the model's receptive-field radius (as evaluation's masks), or radius R", "global"},
       {"curriculum", "on|off", "adaptive start distribution: perturbed targets by success per level, mixed with random starts"},
       {"curriculum-max", "M", "the curriculum's largest level: starts perturbed by 1, 2, 4, …, M random moves (a power of two up to " + std::to_string(ppo::kMaxCurriculumLevel) + ")", "32"},
       {"curriculum-gated", "on|off", "a level is drawn only in proportion to the success of the level before it (for --curriculum-max in the thousands)"},
       {"curriculum-full-budget-reward", "on|off", "per-step rewards of the curriculum's shortened episodes scaled by the target's S_max, not by the short limit"},
       {"imitation", "COEF", "weight of the imitation loss on labelled states (0 = off; N <= 11 with the solver)"},
       {"imitation-source", "solver|planner|planner-revisits", "who labels: the exact solver (every state, N <= 11) or the planner's next move (the greedy shadow's states, any N; needs --greedy-rows; planner-revisits: only where the shadow moved back, needs --greedy-revisit-rows)", "solver"},
       {"imitation-decay", "on|off", "imitation weight falls linearly to 0 over the run"},
       {"anneal-lr", "on|off", "learning rate falls linearly to 0 over the run"},
       {"target-kl", "KL", "an update stops its minibatch steps once a minibatch's approx KL exceeds 1.5·KL (sb3's target_kl; 0 = off)"},
       {"greedy-rows", "N", "imitation rows per minibatch from a greedy shadow environment (0 = off)"},
       {"reversal", "COEF", "weight of the loss −log(1 − π(move straight back)) on every state after a move (default 1; 0 = off)"},
       {"greedy-revisit-rows", "N", "reversal-loss rows per minibatch from greedy shadow environments: the arg-max policy's own moves back (0 = off)"},
       {"greedy-advantage", "COEF", "weight of PPO's objective on the greedy shadow rows' own arg-max moves, with the shadow's advantages (0 = off; needs --greedy-revisit-rows)"},
       {"greedy-end-loops", "on|off", "greedy shadow episodes end where they return to a configuration they had, and the loop's moves get the reversal loss (needs --greedy-revisit-rows)"},
       {"greedy-random-starts", "on|off", "greedy shadow episodes start from random growth, as evaluation's, not from the curriculum (needs --greedy-revisit-rows)"},
       {"revisit-window", "W", "the reversal loss also covers moves back to the episode's last W configurations (default 1: the move straight back)"},
       {"shaping", "COEF", "reward COEF·(bound before − bound after)/N per move, the bound that of cubeswarm bound (default 0 = SPEC §3's reward; pivot2d)"},
       {"self-imitation", "COEF", "weight of self-imitation (Oh et al. 2018): the successful training episodes' moves, where their return beat the critic's value, as extra minibatch rows (0 = off)"},
       {"self-imitation-rows", "N", "replay rows per minibatch with --self-imitation", "16"},
       {"self-imitation-capacity", "S", "states the self-imitation replay keeps (the oldest go first)", "20000"},
       {"select-every", "K", "model selection: every K updates and at the end, greedy success (as eval --end-loops) on validation starts; model/ is the best policy, last-model/ the final one (0 = off)"},
       {"select-episodes", "E", "validation starts of model selection (random growth of the largest target)", "200"},
       {"select-seed", "S", "seed of the validation starts (evaluation's test starts use 1000000)", "2000000"},
       {"select-average", "D", "model selection also validates the running average of the weights (θ̄ ← D·θ̄ + (1 − D)·θ after every update, D in [0, 1)) and keeps it when it is better (0 = off; needs --select-every)"},
       {"init", "DIR", "start from the weights of this trained run (or model directory) of the same architecture: fine-tuning"},
       {"resume", "", "continue from the latest checkpoint in --out (none yet: start from the beginning)"},
       {"ranks", "R", "data-parallel training on R processes of this machine (each --threads threads; see docs/cluster.md)"},
       {"rank", "I", "this process's rank in a data-parallel run (default: RANK, else SLURM_PROCID)"},
       {"world-size", "R", "ranks in the run (default: WORLD_SIZE, else SLURM_NTASKS, else 1)"},
       {"master-addr", "HOST", "rank 0's host, where the ranks meet (default: MASTER_ADDR, else 127.0.0.1)"},
       {"master-port", "P", "the port they meet at (default: MASTER_PORT, else 29500)"},
       {"rank-timeout", "S", "seconds a rank waits for the others before failing", "300"},
       {"quiet", "", "no progress lines"},
       {"out", "DIR", "output directory"}})
          options.push_back(o);
        return options;
      }());
  if (!args.parse(argc, argv)) return 0;

  ppo::TrainConfig config;
  if (auto file = args.get_optional("config")) {
    try {
      config = ppo::train_config_from_json(nlohmann::json::parse(cli::read_file(*file)));
    } catch (const std::exception& e) {
      throw cli::UsageError("--config " + *file + ": " + e.what());
    }
  }
  if (args.has("target") || !args.has("config")) config.target = args.get("target");
  config.model = cli::model_config_from_args(args, config.model);
  try {
    ppo::set_swarm(config, args.has("swarm") ? args.get("swarm") : config.swarm);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--swarm: ") + e.what());
  }
  if (args.has("path")) config.path = args.get("path");
  if (args.has("steps")) config.total_steps = args.get_int("steps");
  if (args.has("episode")) config.episode_steps = int(args.get_int("episode"));
  if (args.has("envs")) config.num_envs = int(args.get_int("envs"));
  if (args.has("seed")) config.seed = std::uint64_t(args.get_int("seed"));
  if (args.has("threads")) config.threads = int(args.get_int("threads"));
  if (args.has("n-steps")) config.n_steps = int(args.get_int("n-steps"));
  auto on_off = [&](const std::string& name, bool& field) {
    if (args.has(name)) field = args.get_on_off(name);
  };
  on_off("end-loops", config.end_loops);
  if (args.has("mask-radius")) {
    const std::string radius = args.get("mask-radius");
    config.mask_radius = radius == "global" ? -1 : radius == "model" ? config.model.receptive_radius() : int(args.get_int("mask-radius"));
  }
  on_off("curriculum", config.curriculum);
  on_off("curriculum-gated", config.curriculum_gated);
  on_off("curriculum-full-budget-reward", config.curriculum_full_budget_reward);
  on_off("imitation-decay", config.imitation_decay);
  on_off("anneal-lr", config.anneal_lr);
  on_off("greedy-end-loops", config.greedy_end_loops);
  on_off("greedy-random-starts", config.greedy_random_starts);
  if (args.has("curriculum-max")) config.curriculum_max = int(args.get_int("curriculum-max"));
  if (args.has("target-kl")) config.target_kl = args.get_double("target-kl");
  if (args.has("imitation")) config.imitation_coef = args.get_double("imitation");
  if (args.has("greedy-rows")) config.imitation_greedy_rows = int(args.get_int("greedy-rows"));
  if (args.has("imitation-source")) config.imitation_source = args.get("imitation-source");
  if (args.has("reversal")) config.reversal_coef = args.get_double("reversal");
  if (args.has("greedy-revisit-rows")) config.greedy_revisit_rows = int(args.get_int("greedy-revisit-rows"));
  if (args.has("greedy-advantage")) config.greedy_advantage_coef = args.get_double("greedy-advantage");
  if (args.has("revisit-window")) config.revisit_window = int(args.get_int("revisit-window"));
  if (args.has("shaping")) config.shaping_coef = args.get_double("shaping");
  if (args.has("self-imitation")) config.self_imitation_coef = args.get_double("self-imitation");
  if (args.has("self-imitation-rows")) config.self_imitation_rows = int(args.get_int("self-imitation-rows"));
  if (args.has("self-imitation-capacity")) config.self_imitation_capacity = int(args.get_int("self-imitation-capacity"));
  if (args.has("init")) config.init_model = args.get("init");
  if (args.has("select-every")) config.select_every = int(args.get_int("select-every"));
  if (args.has("select-episodes")) config.select_episodes = int(args.get_int("select-episodes"));
  if (args.has("select-seed")) config.select_seed = std::uint64_t(args.get_int("select-seed"));
  if (args.has("select-average")) config.select_average = args.get_double("select-average");
  try {
    ppo::validate(config);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }

  ppo::TrainOptions options;
  options.out_dir = args.get("out");
  options.resume = args.has("resume");
  options.progress = !args.has("quiet");
  if (args.has("ranks")) {
    const long long ranks = args.get_int("ranks");
    if (ranks < 1) throw cli::UsageError("--ranks must be at least 1");
    if (args.has("rank") || args.has("world-size"))
      throw cli::UsageError("--ranks starts the ranks itself: no --rank or --world-size with it");
    if (ranks > 1) {
      const int port = args.has("master-port") ? int(args.get_int("master-port")) : cli::free_loopback_port();
      return cli::run_local_ranks(arguments_without_ranks(argc, argv), int(ranks), port);
    }
  }
  const ppo::RankAddress address = args.has("ranks") ? ppo::RankAddress{} : rank_address(args);
  std::unique_ptr<ppo::GlooCommunicator> ranks;
  if (address.world_size > 1) ranks = std::make_unique<ppo::GlooCommunicator>(address);
  options.ranks = ranks.get();
  const ppo::TrainSummary summary = ppo::train(config, options);
  if (address.rank != 0) return 0;
  const ppo::UpdateLog& last = summary.log.back();
  nlohmann::json result = {{"out", options.out_dir},
                           {"steps", summary.steps},
                           {"seconds", summary.seconds},
                           {"updates", last.update},
                           {"gflop", summary.flops / 1e9},
                           {"final_success_rate", std::isfinite(last.success_rate) ? nlohmann::json(last.success_rate)
                                                                                   : nlohmann::json(nullptr)}};
  if (summary.selected_update > 0)
    result["selected_update"] = summary.selected_update, result["selected_validation_success"] = summary.selected_success;
  if (summary.selected_update > 0 && config.select_average > 0)
    result["selected_from"] = summary.selected_average ? "average" : "policy";
  std::cout << result.dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"train", "train a policy with masked PPO", run_train});

}  // namespace
}  // namespace cubeswarm
