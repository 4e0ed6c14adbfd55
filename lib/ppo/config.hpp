#pragma once
// One configuration struct for a training run, with documented defaults: the environment budget
// (SPEC §3), the policy architecture (SPEC §5) and sb3-contrib MaskablePPO's defaults (SPEC §6).
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gnn/model_config.hpp"

namespace cubeswarm::env {
struct Target;
}

namespace cubeswarm::ppo {

/// The largest curriculum level, curriculum_max's bound. m random moves drift slowly from the target: at
/// line:25 the move bound of a start m moves away averages 8.9 at m = 32, 34 at 256 and 89 at 2048, where
/// random growth's is 116 (docs/SCALING.md), so the levels that reach random growth's distance go to 4096.
inline constexpr int kMaxCurriculumLevel = 4096;

struct TrainConfig {
  // --- environment (SPEC §3) ---
  std::string swarm = "pivot2d";  ///< the swarm model (env/swarm_model.hpp): pivot2d | slide2d | pivot3d; set with set_swarm
  std::string target = "line";  ///< built-in target name or a shape file (ASCII art or JSON)
  int episode_steps = 0;        ///< S_max; 0 = the target's (line 300, table/chair 800, sunshield 2000)
  long long total_steps = 0;    ///< environment steps; 0 = the target's (40 000 / 100 000 / 120 000)
  int num_envs = 16;            ///< environments stepped together (the paper's stack used one; measured in docs/ppo.md)

  /// Training episodes end where they return to a configuration they had (cube for cube), as a failure
  /// with nothing bootstrapped past it (env::OnRevisit::kTerminate): the rule `eval --end-loops` and model
  /// selection judge the policy by. Without it a sampled loop only costs the reversal loss; at 25 cubes
  /// the runs' collapses began with the sampled policy moving back (docs/SCALING.md). The loop's moves get
  /// the reversal loss however long it was. Off by default (a saved config.json omits it when off).
  bool end_loops = false;
  /// The connectivity check of the training masks (rollout and greedy shadow): −1 global (SPEC §6, the
  /// default), R ≥ 0 the local check of radius R that test time uses at the model's receptive-field
  /// radius (SPEC §2, §7). Trained on global masks, a policy builds shapes at 50 cubes and more whose long
  /// cycles the local check cannot see round, so that it lets one cube move and nothing else; with R it
  /// meets those masks in training (docs/SCALING.md). A locally stuck state ends its episode, a failure.
  /// Omitted from config.json when −1.
  int mask_radius = -1;

  // --- policy (SPEC §5) ---
  gnn::ModelConfig model{"cnn", 3, {1, 64, 512, 32}, "exact"};  ///< family, kernel, channels, variant
  std::string path = "graph";  ///< graph (message passing) | dense (bounding-box conv2d reference)

  // --- masked PPO (MaskablePPO's defaults, but for the rollout split over 16 environments and the
  //     learning rate annealed, both measured in docs/ppo.md) ---
  int n_steps = 128;            ///< rollout length per environment (16 × 128 = MaskablePPO's 2048 per update)
  int batch_size = 64;          ///< minibatch size
  int n_epochs = 10;            ///< passes over each rollout
  double learning_rate = 3e-4;  ///< Adam
  bool anneal_lr = true;        ///< true: falls linearly to 0 over the updates (CleanRL's default); false: constant (sb3's)
  double adam_eps = 1e-5;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip_range = 0.2;      ///< ratio clipping; no value clipping
  double ent_coef = 0.0;
  double vf_coef = 0.5;
  double max_grad_norm = 0.5;
  /// > 0: an update stops taking minibatch steps once a minibatch's approx KL (measured before its step,
  /// against the rollout's policy) exceeds 1.5 · target_kl, as sb3's target_kl does. At 25 cubes and up the
  /// mean approx KL of an update reached 0.1–0.6 mid-run, where the policy (and greedy success) collapsed for
  /// tens of updates (docs/SCALING.md); this bounds how far one rollout moves the policy. 0 = off, every
  /// update takes n_epochs passes (a saved config.json omits the key when 0).
  double target_kl = 0;

  // --- start distribution: the adaptive reverse curriculum (ppo/start_curriculum.hpp) ---
  bool curriculum = true;               ///< false: every episode starts from random growth (SPEC §3)
  int curriculum_max = 32;              ///< largest perturbation level m (levels 1, 2, 4, …; a power of two ≤ kMaxCurriculumLevel)
  int curriculum_window = 20;           ///< episodes per level in its success estimate
  double curriculum_floor = 0.05;       ///< weight every level keeps
  double curriculum_random_min = 0.1;   ///< random-growth share once anything is learned
  double curriculum_random_max = 0.9;   ///< random-growth share when every level is mastered
  int curriculum_steps_per_move = 20;   ///< a start m moves away ends after min(S_max, this · m) steps (0: S_max)
  /// Level k's weight p_{k−1}(ε + 1 − p_k) instead of ε + p_{k−1}(1 − p_k): levels beyond the frontier wait
  /// for their predecessor's successes (for curriculum_max in the thousands; ppo/start_curriculum.hpp).
  /// Off by default (a saved config.json omits it when off).
  bool curriculum_gated = false;
  /// Per-step rewards of the curriculum's shortened episodes scaled by the target's S_max, not by the short
  /// limit (env/reward.hpp: scaled by the limit, staying next to a 25-cube line paid more than reaching
  /// it). Off by default, SPEC §3 read literally (a saved config.json omits it when off).
  bool curriculum_full_budget_reward = false;

  // --- demonstrations from the exact optimum (SPEC §4, N <= 11) ---
  /// Weight of the imitation loss −log Σ_{a optimal} π(a|s) over the rollout's own states, labelled
  /// by the solver (DAgger-style relabelling as an auxiliary loss beside PPO's); 0 = off. Targets of
  /// more than 11 cubes (beyond the solver) train without it.
  double imitation_coef = 0.1;
  /// true: the weight falls linearly from imitation_coef at the first update to 0 at the last (demonstrations
  /// guide the start, PPO's own objective has the last word); false: constant.
  bool imitation_decay = false;
  /// > 0: one more environment steps alongside the rollout with the policy's arg-max actions (the
  /// deployed policy); each minibatch gets this many of its labelled states as imitation-only rows
  /// (DAgger on the states greedy evaluation visits; needs imitation_coef > 0). 0 = off.
  int imitation_greedy_rows = 0;
  /// Who labels: "solver" (the exact optimum's moves, every state; N <= 11) or "planner" (the first move of
  /// env::Planner's plan, any N: the shadow's states only, as the imitation_greedy_rows rows; the planner
  /// takes ~25 ms a state at 25 cubes). With the planner the imitation loss is −log π(a_planner|s), the
  /// mean over the shadow rows: it says which move to take where the arg-max policy goes, which the
  /// revisit loss (which moves not to take) does not. "planner" needs imitation_greedy_rows > 0, one
  /// target, pivot2d. "planner-revisits": the planner's label only on the shadow rows whose arg-max move
  /// went back to one of the last revisit_window configurations (the others get no imitation loss): where
  /// the revisit loss says which move not to take, the planner says which to take (needs
  /// greedy_revisit_rows > 0). A saved config.json omits the key when it is "solver".
  std::string imitation_source = "solver";

  // --- reversals ---
  /// Weight of the loss −log(1 − π(reverse | s)) on every rollout state whose previous move is in the
  /// rollout, `reverse` the action moving the same cube straight back (ppo/reversals.hpp): a shortest
  /// reconfiguration never undoes its last move, and greedy loops are such 2-cycles. 0 = off. Default 1
  /// since the 40-run grid with it (docs/ppo.md "After the grid"); a saved config.json omits the key
  /// exactly when it is 0, so run directories from before it existed read back as 0.
  double reversal_coef = 1;
  /// The reversal loss covers the moves back to any of the episode's last revisit_window configurations
  /// (ppo/reversals.hpp): 1 = the move straight back; longer windows also the 5- and 6-cycles in which two
  /// cubes take each other's places (the greedy loops at N = 25). 1 to 64; a saved config.json omits it
  /// exactly when it is 1.
  int revisit_window = 1;
  /// > 0: greedy shadow environments step alongside the rollout with the policy's arg-max actions (the
  /// deployed policy, SPEC §7), and every minibatch gets this many of their states as rows of the
  /// reversal loss alone, labelled by the moves back to the shadow episode's last revisit_window
  /// configurations: the arg-max policy's own cycles, which the sampled rollout's noise leaves and PPO never
  /// sees (docs/SCALING.md). ceil(greedy_revisit_rows · num_envs / batch_size) shadow environments, so that a
  /// shadow state serves about as many minibatches as a rollout sample. With imitation_greedy_rows too, the
  /// shadow rows number the larger of the two and each gets both losses. Needs reversal_coef > 0; one rank
  /// only; 0 = off (a saved config.json omits it exactly when it is 0).
  int greedy_revisit_rows = 0;
  /// > 0: the shadow rows also get PPO's clipped objective on the arg-max move they took, with this
  /// weight and the shadow's own advantages (GAE over its rewards and the critic's values), normalised over
  /// the shadow rollout. The revisit loss only says which moves not to take, and spreads their probability
  /// over the rest; this says which of the deployed policy's own moves paid off (with shaping_coef: which
  /// brought the move bound closer) and which did not. Needs greedy_revisit_rows > 0; 0 = off (a saved
  /// config.json omits it exactly when it is 0).
  double greedy_advantage_coef = 0;
  /// The shadow environments end an episode where it returns to any configuration it had (cube for cube),
  /// as `eval --end-loops` does, and every move of that loop gets the revisit loss however long it was
  /// (ppo/reversals.hpp; the window sees only the last revisit_window configurations). Without it
  /// an arg-max loop longer than the window repeats unseen until S_max, and the few shadow environments
  /// meet few starts. Needs greedy_revisit_rows > 0; off by default (a saved config.json omits it when off).
  bool greedy_end_loops = false;
  /// The shadow's episodes start from random growth only, as greedy evaluation's do (SPEC §7), rather than
  /// from the curriculum's distribution. Needs greedy_revisit_rows > 0; off by default (omitted when off).
  bool greedy_random_starts = false;

  // --- self-imitation ---
  /// > 0: self-imitation learning (Oh et al. 2018, ICML): the states of the training episodes that reached
  /// the target are kept with the action taken and the discounted return R that followed
  /// (ppo/success_replay.hpp), and every minibatch gets self_imitation_rows of them, drawn at random, as
  /// rows of the loss  −log π(a|s)·(R − V(s))₊ + ½·0.01·((R − V(s))₊)²  (mean over the rows; (R − V)₊
  /// not differentiated in the first term, 0.01 Oh et al.'s value weight), with this weight. The greedy
  /// policy loops where the sampled one, whose successful episodes are loop-free with end_loops, gets
  /// through (docs/SCALING.md): this raises the arg-max toward the moves of the episodes that got through,
  /// where they did better than the critic expected. Measured, it did not: from scratch it kept the policy
  /// broad and stopped sunshield*2's take-off (docs/SCALING.md, twenty-second session). One rank only;
  /// 0 = off (a saved config.json omits the three keys when off).
  double self_imitation_coef = 0;
  int self_imitation_rows = 16;
  int self_imitation_capacity = 20000;  ///< states kept (the oldest go first)

  // --- model selection ---
  /// > 0: every select_every updates, and after the last, the policy is evaluated as `eval --end-loops`
  /// does (greedy, masks at the model's receptive-field radius, an episode that returns to a configuration
  /// fails) on select_episodes random-growth starts of the largest target, drawn from select_seed; out_dir/model
  /// is then the best of those policies (ties: the later), out_dir/last-model the final one, and
  /// selection.json lists every validation. Greedy success swings between 0% and 96% from one checkpoint to the next
  /// in one run (docs/SCALING.md), so the last update's policy is a draw. Training itself is unchanged: the
  /// same steps and weights as without it. 0 = off (a saved config.json omits the three keys when off).
  int select_every = 0;
  int select_episodes = 200;
  /// The validation starts' seed: episode i starts from derive_seed(select_seed, i), as evaluation's
  /// (EvalConfig::seed), and differs from evaluation's default 1 000 000 so that the test starts are not the
  /// ones a model was chosen on.
  std::uint64_t select_seed = 2'000'000;
  /// > 0 (with select_every): the run also keeps θ̄, the exponential moving average of the policy's weights
  /// (θ̄ ← d·θ̄ + (1 − d)·θ after every update, d this decay; ppo/weights.hpp), and every validation
  /// evaluates it too, on the same starts; the model is the best of all validated policies and averages
  /// (ties: the later, and at one update the policy). The greedy policy swings between consecutive
  /// checkpoints while the sampled one is steady (docs/SCALING.md); an average of the last ~1/(1 − d)
  /// updates' weights is a candidate that does not hang on one update. Training is unchanged; validation
  /// takes twice as long. In [0, 1); 0 = off (a saved config.json omits the key when 0).
  double select_average = 0;

  // --- reward shaping ---
  /// Weight of the move bound's shaping (env/reward.hpp): every step gains
  /// shaping_coef · (LB(s) − LB(s'))/N, LB the admissible move bound, so a move that brings the bound one
  /// closer pays shaping_coef/N at once where SPEC §3's success reward is hundreds of moves away.
  /// pivot2d only; 0 = SPEC §3's reward (a saved config.json omits the key exactly when it is 0).
  double shaping_coef = 0;

  // --- run ---
  /// A trained run directory (or a model directory) whose weights start this run instead of the
  /// orthogonal initialisation: fine-tuning, e.g. a line policy of 16 cubes continued at 25. Its
  /// architecture and swarm must be this config's. "" = orthogonal init (a saved config.json omits it).
  std::string init_model;
  std::uint64_t seed = 0;
  int threads = 2;                   ///< intra-op threads (results are reproducible per thread count)
  int checkpoint_every = 5;          ///< updates between checkpoints (0 = only at the end)
};

/// Checks ranges and names (and the model config, which must be for the config's swarm); throws
/// std::invalid_argument naming the field.
void validate(const TrainConfig& config);
/// Sets the swarm and the model's swarm and action count to match. Throws std::invalid_argument for an
/// unknown name.
void set_swarm(TrainConfig& config, const std::string& swarm);

/// `config` with the budgets left at 0 (episode_steps, total_steps) taken from `target`, and without
/// solver demonstrations for targets beyond the exact solver (more than 11 cubes: imitation_coef and
/// imitation_greedy_rows become 0 unless the planner labels), as train() runs it and writes
/// it to config.json.
TrainConfig with_target_budget(TrainConfig config, const env::Target& target);
/// The same for training on several sizes at once: steps from the largest target; episode_steps stays
/// 0 so that every size keeps its own S_max; no imitation (the labels come from one target's solver);
/// throws std::invalid_argument when the planner labels (its labels are one target's).
TrainConfig with_target_budget(TrainConfig config, const std::vector<env::Target>& targets);

/// JSON with every field ("model" nested; "swarm" only when not pivot2d, so pivot2d's config.json stay as
/// they were); from_json accepts a subset and rejects unknown keys, and a "swarm" without the model's
/// own sets the model's too.
nlohmann::json to_json(const TrainConfig& config);
TrainConfig train_config_from_json(const nlohmann::json& j);

}  // namespace cubeswarm::ppo
