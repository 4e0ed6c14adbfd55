// cubeswarm train: masked PPO for one target (SPEC §6), writing the model and its training record.
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "cubeswarm/model_options.hpp"
#include "ppo/config.hpp"
#include "ppo/trainer.hpp"

namespace cubeswarm {
namespace {

int run_train(int argc, char** argv) {
  cli::ArgParser args(
      "train",
      "Trains a policy with masked PPO (defaults: sb3-contrib MaskablePPO's, SPEC §6) and writes into --out:\n"
      "model/ (model.pt + model.json), the resolved config.json, metrics.csv (one row per update), curve.svg and\n"
      "checkpoints/. Options override --config, which overrides the defaults. Progress goes to stderr.",
      [] {
        std::vector<cli::Option> options = {
            {"config", "FILE.json", "training config (keys as in DIR/config.json of a previous run)"},
            {"target", "NAME|FILE", "built-in target, line:N, rect:WxH, SHAPE*k, a shape file, or line:A-B (every episode draws a size)", "line"}};
        for (cli::Option& o : cli::model_options(ppo::TrainConfig{}.model)) options.push_back(o);
        for (cli::Option& o : std::vector<cli::Option>{
       {"path", "graph|dense", "forward on the graph (message passing) or the dense conv2d reference"},
       {"steps", "N", "environment steps (0 = the target's budget)"},
       {"episode", "N", "episode step limit S_max (0 = the target's)"},
       {"envs", "N", "environments stepped together"},
       {"seed", "S", "random seed"},
       {"threads", "N", "intra-op threads"},
       {"n-steps", "N", "rollout length per environment (steps per update = n-steps × envs)"},
       {"curriculum", "on|off", "adaptive start distribution: perturbed targets by success per level, mixed with random starts"},
       {"imitation", "COEF", "weight of the imitation loss on solver-labelled states (0 = off; N <= 11)"},
       {"imitation-decay", "on|off", "imitation weight falls linearly to 0 over the run"},
       {"anneal-lr", "on|off", "learning rate falls linearly to 0 over the run"},
       {"greedy-rows", "N", "imitation rows per minibatch from a greedy shadow environment (0 = off)"},
       {"reversal", "COEF", "weight of the loss −log(1 − π(move straight back)) on every state after a move (default 1; 0 = off)"},
       {"resume", "", "continue from the latest checkpoint in --out (none yet: start from the beginning)"},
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
  if (args.has("path")) config.path = args.get("path");
  if (args.has("steps")) config.total_steps = args.get_int("steps");
  if (args.has("episode")) config.episode_steps = int(args.get_int("episode"));
  if (args.has("envs")) config.num_envs = int(args.get_int("envs"));
  if (args.has("seed")) config.seed = std::uint64_t(args.get_int("seed"));
  if (args.has("threads")) config.threads = int(args.get_int("threads"));
  if (args.has("n-steps")) config.n_steps = int(args.get_int("n-steps"));
  auto on_off = [&](const std::string& name, bool& field) {
    if (!args.has(name)) return;
    const std::string v = args.get(name);
    if (v != "on" && v != "off") throw cli::UsageError("--" + name + " must be on or off, got '" + v + "'");
    field = v == "on";
  };
  on_off("curriculum", config.curriculum);
  on_off("imitation-decay", config.imitation_decay);
  on_off("anneal-lr", config.anneal_lr);
  if (args.has("imitation")) config.imitation_coef = args.get_double("imitation");
  if (args.has("greedy-rows")) config.imitation_greedy_rows = int(args.get_int("greedy-rows"));
  if (args.has("reversal")) config.reversal_coef = args.get_double("reversal");
  try {
    ppo::validate(config);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }

  ppo::TrainOptions options;
  options.out_dir = args.get("out");
  options.resume = args.has("resume");
  options.progress = !args.has("quiet");
  const ppo::TrainSummary summary = ppo::train(config, options);
  const ppo::UpdateLog& last = summary.log.back();
  std::cout << nlohmann::json{{"out", options.out_dir},
                              {"steps", summary.steps},
                              {"seconds", summary.seconds},
                              {"updates", last.update},
                              {"gflop", summary.flops / 1e9},
                              {"final_success_rate", std::isfinite(last.success_rate) ? nlohmann::json(last.success_rate)
                                                                                      : nlohmann::json(nullptr)}}
                   .dump()
            << "\n";
  return 0;
}

const bool registered = cli::register_command({"train", "train a policy with masked PPO", run_train});

}  // namespace
}  // namespace cubeswarm
