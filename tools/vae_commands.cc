#include "tools/vae_commands.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/progress.h"
#include "core/rng.h"
#include "perception/experiment_suite.h"
#include "perception/vae.h"
#include "perception/vae_plugin.h"
#include "pipeline/locale_cache.h"
#include "triallog/trial_log.h"

namespace lagr::tools {

namespace fs = std::filesystem;

namespace {

constexpr int kFigurePatches = 12;

std::string CacheDir(const TrainVaeArgs& a, const perception::ExperimentSuite& s) {
  if (!a.cache_dir.empty()) return a.cache_dir;
  if (!s.cache_dir.empty()) return s.cache_dir;
  return (fs::absolute(a.out_dir).lexically_normal().parent_path() / "cache").string();
}

std::vector<std::pair<std::string, triallog::TrialLog>> NonTestLogs(
    const TrainVaeArgs& a, const perception::ExperimentSuite& suite) {
  std::vector<std::pair<std::string, triallog::TrialLog>> logs;
  for (const auto& loc : suite.locales) {
    if (loc.role == "test" || loc.role == "unused") continue;
    const auto r = pipeline::ResolveLocale(loc, CacheDir(a, suite), true, a.threads);
    std::fprintf(stderr, "[%s] %s log %s\n", loc.name.c_str(), r.simulated ? "simulated" : "using",
                 r.dir.c_str());
    logs.emplace_back(loc.name, triallog::ReadTrialLog(r.dir));
  }
  if (logs.empty())
    throw std::runtime_error(a.suite_file + ": the suite has no non-test locale for the VAE");
  return logs;
}

void WritePng(const fs::path& path, const cv::Mat& img) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw core::IoError(path.string() + ": error: encode");
  core::WriteFileAtomic(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// A seeded sample of the training patches for the figure.
perception::PatchBytes FigurePatches(const perception::PatchBytes& all, uint64_t seed) {
  const int64_t n = std::min<int64_t>(kFigurePatches, all.n), len = 28 * 28 * 3;
  perception::PatchBytes p{n, {}};
  core::Rng rng(seed, "vae-figure");
  for (int64_t i = 0; i < n; ++i) {
    const int64_t j = static_cast<int64_t>(rng.Below(all.n));
    p.data.insert(p.data.end(), all.data.begin() + j * len, all.data.begin() + (j + 1) * len);
  }
  return p;
}

void WriteTables(const fs::path& dir, const perception::VaeTrainingData& data,
                 const std::vector<double>& loss) {
  std::string t = "epoch,mean_loss\n";
  for (size_t e = 0; e < loss.size(); ++e)
    t += std::to_string(e + 1) + "," + std::to_string(loss[e]) + "\n";
  core::WriteFileAtomic(dir / "training.csv", t);
  std::string s = "locale,log,stop,patches\n";
  for (const auto& im : data.images)
    s += im.locale + "," + im.log_dir + "," + std::to_string(im.stop) + "," +
         std::to_string(im.patches) + "\n";
  core::WriteFileAtomic(dir / "patches.csv", s);
}

}  // namespace

int TrainVae(const TrainVaeArgs& args) {
  if ((args.patches != -1 && args.patches < 100) || (args.epochs != -1 && args.epochs < 1) ||
      (args.stops != -1 && args.stops < 1))
    throw std::invalid_argument("train-vae: need --patches >= 100, --epochs >= 1, --stops >= 1");
  const perception::ExperimentSuite suite = perception::LoadExperimentSuite(args.suite_file);
  // The command line overrides the suite's vae: counts.
  TrainVaeArgs a = args;
  if (a.patches == -1) a.patches = suite.vae.patches;
  if (a.epochs == -1) a.epochs = suite.vae.epochs;
  if (a.stops == -1) a.stops = suite.vae.stops;
  perception::VaePlugin();  // a missing libtorch plugin fails before anything is simulated
  core::AtomicDir out(a.out_dir, a.force);
  const auto logs = NonTestLogs(a, suite);
  perception::VaeDataOptions d;
  d.patches = a.patches;
  d.stops_per_locale = a.stops;
  d.seed = a.seed >= 0 ? uint64_t(a.seed) : suite.seed;
  const perception::VaeTrainingData data = perception::SampleVaePatches(logs, d);
  std::fprintf(stderr, "train-vae: %lld patches from %zu images of %zu locales\n",
               static_cast<long long>(data.patches.n), data.images.size(), logs.size());
  perception::VaeNet net(perception::VaeConfig{}, d.seed);
  perception::VaeTrainOptions opt;
  opt.epochs = a.epochs;
  opt.threads = a.threads;
  opt.seed = d.seed;
  core::Progress prog("train-vae", "batches", 5);
  opt.on_batch = [&](int64_t done, int64_t total, double) { prog.Update(done, total); };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> loss = net.Train(data.patches, opt);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  prog.Done();
  perception::VaeModelInfo info;
  info.seed = d.seed;
  info.epochs = opt.epochs;
  info.batch = opt.batch;
  info.grad_chunks = opt.grad_chunks;
  info.learning_rate = opt.learning_rate;
  info.patches = data.patches.n;
  info.epoch_loss = loss;
  perception::SaveVaeModel((out.path() / "vae.model").string(), net, info);
  WritePng(out.path() / "reconstruction.png",
           perception::ReconstructionFigure(net, FigurePatches(data.patches, d.seed), a.threads));
  WriteTables(out.path(), data, loss);
  out.Commit();
  std::printf("train-vae: %lld patches x %d epochs in %.1f s (%.0f patches/s); loss %.1f -> %.1f\n",
              static_cast<long long>(data.patches.n), opt.epochs, s,
              double(data.patches.n / opt.batch * opt.batch) * opt.epochs / s, loss.front(),
              loss.back());
  std::printf("wrote %s\n", a.out_dir.c_str());
  return 0;
}

TrainVaeCommand AddTrainVaeCommand(CLI::App& app) {
  TrainVaeCommand c{app.add_subcommand("train-vae",
                                       "train the VAE of thesis §6.1 on the suite's non-test "
                                       "locales' left-camera images"),
                    std::make_shared<TrainVaeArgs>()};
  TrainVaeArgs& a = *c.args;
  c.sub->add_option("suite", a.suite_file, "experiment suite YAML")->required();
  c.sub->add_option("--out", a.out_dir, "output folder")->required();
  c.sub->add_option("--cache", a.cache_dir,
                    "cache of simulated locales (default: the suite's, else OUT/../cache)");
  c.sub->add_option("--patches", a.patches,
                    "training patches (default: the suite's vae.patches, 12000; thesis 60000)");
  c.sub->add_option("--epochs", a.epochs,
                    "epochs (default: the suite's vae.epochs, 10; thesis 100)");
  c.sub->add_option("--stops", a.stops, "stops per locale (default: the suite's vae.stops, 5)");
  c.sub->add_option("--seed", a.seed, "seed (default: the suite's)");
  c.sub->add_option("--threads", a.threads, "worker threads (default: all cores)");
  c.sub->add_flag("--force", a.force, "replace an existing output folder");
  return c;
}

}  // namespace lagr::tools
