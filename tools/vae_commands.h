#pragma once
// `lagrsim train-vae SUITE --out DIR`: trains the VAE of thesis §6.1 (perception/vae.h) on the
// left-camera images of 5 stops of each of the suite's non-test locales (roles train,
// validation, vae; simulated and cached like the experiments' locales) and writes into DIR,
// atomically: vae.model (the model file), reconstruction.png (inputs above reconstructions),
// training.csv (loss per epoch) and patches.csv (the images the patches came from).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

namespace lagr::tools {

struct TrainVaeArgs {
  std::string suite_file, out_dir, cache_dir;
  /// -1: the suite's `vae:` values (reduced defaults 12000, 10, 5; the thesis: 60000, 100, 5).
  int64_t patches = -1;
  int epochs = -1;
  int stops = -1;     ///< stops per locale
  int64_t seed = -1;  ///< -1: the suite's seed
  int threads = 0;    ///< 0: all cores
  bool force = false;
};

/// Trains and writes the model; returns the exit code, throws on errors.
int TrainVae(const TrainVaeArgs& a);

struct TrainVaeCommand {
  CLI::App* sub = nullptr;
  std::shared_ptr<TrainVaeArgs> args;
};
/// Adds the `train-vae` subcommand to `app` (tools/lagrsim_main.cc).
TrainVaeCommand AddTrainVaeCommand(CLI::App& app);

}  // namespace lagr::tools
