#pragma once
// `lagrsim evaluate SUITE --seeds N --out DIR [--jobs J] [--control nuisance-off] [--features F]
// [--vision-seeds K] [--vae-patches P] [--vae-epochs E] [--proprio-only] [--threads T]`
// (docs/evaluation.md): for every evaluation seed and variant (the default world, and with
// --control the nuisance-off control) one unit — the suite's locales simulated at that seed
// (evaluate/world.h), the sensor selection, the proprio experiment with its winner, on the first
// K seeds of the default variant the VAE and the vision floor, ceiling and self-supervision, and
// the registration quality of every locale — each unit in its own child process (the hidden
// `evaluate-seed`, through sweep/pool.h's RunChildren) with a completion marker written last
// (evaluate/unit.h), so a rerun redoes only the units not done. Then DIR/evaluation.md,
// evaluation.csv and evaluation_seeds.csv (evaluate/summary.h), atomically.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace lagr::tools {

struct EvaluateArgs {
  std::string suite_file, out_dir;
  int seeds = 5;
  int jobs = 1;
  int threads = 0;      ///< per unit; 0: cores / jobs (at least 1)
  std::string control;  ///< "" or nuisance-off
  std::string features = "vae";
  int vision_seeds = -1;      ///< -1: every seed
  int64_t vae_patches = -1;   ///< -1: the suite's vae.patches
  int vae_epochs = -1;        ///< -1: the suite's vae.epochs
  bool proprio_only = false;  ///< no lidar, cameras, registration or vision
  // evaluate-seed (one unit):
  std::string variant = "default";
  int seed = 1;
  bool vision = false;
};

struct EvaluateCommands {
  CLI::App *evaluate = nullptr, *seed = nullptr;
  std::shared_ptr<EvaluateArgs> args;
};
EvaluateCommands AddEvaluateCommands(CLI::App& app);
/// Runs the command that was given; -1 when neither was. Throws on errors (the caller's error
/// boundary reports them).
int DispatchEvaluate(const EvaluateCommands& c);

}  // namespace lagr::tools
