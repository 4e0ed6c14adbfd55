// cubeswarm mirror: a trained model's mirror image, as a run directory of its own.
#include <filesystem>
#include <iostream>

#include "cubeswarm/cli.hpp"
#include "ppo/trained_policy.hpp"

namespace cubeswarm {
namespace {

int run_mirror(int argc, char** argv) {
  cli::ArgParser args(
      "mirror",
      "Writes the mirror image of a trained cnn or rot network (pivot2d): the policy that acts on an\n"
      "ensemble as the model acts on its mirror image (x -> -x), ccw and cw exchanged. The cnn family has no\n"
      "mirror tying, so seeds of one setting learn either handedness; mirroring aligns them, e.g. for\n"
      "`eval --ensemble`. --out becomes a run directory (config.json of the model's run, model/) that\n"
      "eval, swarm, info and export-dense read. Prints the model's metadata as one JSON object.",
      {{"model", "DIR", "trained run directory, or a model directory of one (RUN/model, RUN/last-model)"},
       {"out", "DIR", "the mirrored run directory to write (must not hold a run already)"}});
  if (!args.parse(argc, argv)) return 0;
  const std::string out = args.get("out");
  if (std::filesystem::exists(std::filesystem::path(out) / "config.json"))
    throw cli::UsageError("--out " + out + " holds a run already (config.json); choose another directory");
  std::cout << ppo::write_mirrored_run(args.get("model"), out).dump() << "\n";
  return 0;
}

const bool registered = cli::register_command({"mirror", "a trained model's mirror image (x -> -x), as a run", run_mirror});

}  // namespace
}  // namespace cubeswarm
