// lagrsim: the command line of the testbed.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <functional>
#include <memory>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/progress.h"

#include "perception/experiment_suite.h"
#include "pipeline/batch.h"
#include "pipeline/simulate.h"
#include "regress/extero_truth.h"
#include "report/extero_figures.h"
#include "report/html_report.h"
#include "report/proprio_figures.h"
#include "report/signal_table.h"
#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "scenes/top_view.h"
#include "tools/evaluate_commands.h"
#include "tools/experiment_commands.h"
#include "tools/import_commands.h"
#include "tools/regress_commands.h"
#include "tools/sweep_commands.h"
#include "tools/vae_commands.h"

namespace {

using lagr::core::ConfigError;

// The one error boundary of the commands: runs `command` and maps an escaping exception
// (core::ConfigError, core::IoError, any std::exception) to its message on stderr and exit
// code 1. With a `context` (the input file) the message reads "CONTEXT: error: MESSAGE".
int Guarded(const std::function<int()>& command, const std::string& context = "") {
  try {
    return command();
  } catch (const std::exception& e) {
    if (context.empty())
      std::fprintf(stderr, "%s\n", e.what());
    else
      std::fprintf(stderr, "%s: error: %s\n", context.c_str(), e.what());
    return 1;
  }
}

// A PNG written through a temporary sibling renamed into place (core/atomic_file.h).
void WritePngAtomic(const cv::Mat& img, const std::string& path) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error("cannot write " + path);
  lagr::core::WriteFileAtomic(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

int Validate(const std::vector<std::string>& files, bool experiment) {
  int bad = 0;
  for (const auto& f : files) {
    try {
      if (experiment)
        lagr::perception::LoadExperimentSuite(f);
      else
        lagr::scenarios::LoadScenario(f);
      std::cout << f << ": ok\n";
    } catch (const ConfigError& e) {
      std::cerr << e.what() << "\n";
      ++bad;
    }
  }
  return bad ? 1 : 0;
}

int Scene(const std::string& file, const std::string& png, int seed) {
  return Guarded([&] {
    auto sc = lagr::scenarios::LoadScenario(file);
    if (seed >= 0) sc.seed = static_cast<uint64_t>(seed);
    const auto scene = lagr::scenes::BuildScene(sc);
    std::printf(
        "%s: grid %d x %d cells (%.2f m), %zu stems, %zu bushes, %zu trees, %zu waypoints\n",
        sc.name.c_str(), scene.ground.nx, scene.ground.ny, scene.ground.cell, scene.stems.size(),
        scene.bushes.size(), scene.trees.size(), scene.path.waypoints_x.size());
    if (!png.empty()) {
      if (!cv::imwrite(png, lagr::scenes::DrawTopView(scene, 20))) {
        std::fprintf(stderr, "error: cannot write %s\n", png.c_str());
        return 1;
      }
    }
    return 0;
  });
}

int Simulate(const std::string& file, const std::string& out, int64_t seed, bool force, int threads,
             bool no_extero) {
  lagr::scenarios::Scenario sc;
  lagr::scenarios::SuiteSpec suite;
  if (const int rc = Guarded([&] {
        sc = lagr::scenarios::LoadScenario(file, &suite);
        return 0;
      }))
    return rc;
  if (seed >= 0) sc.seed = static_cast<uint64_t>(seed);
  if (no_extero) {
    sc.lidar.enabled = false;
    sc.cameras.enabled = false;
  }
  return Guarded(
      [&] {
        lagr::core::Progress prog(sc.name, "s simulated", 25);
        const auto r = lagr::pipeline::SimulateToLog(
            sc, sc.suite.empty() ? nullptr : &suite, out, force,
            [&](double t, double e) { prog.Update(t, e); }, threads);
        prog.Done();
        std::printf("%s", lagr::sim::TrialSummary::Header().c_str());
        std::printf("%s", r.summary.Row(sc.name).c_str());
        std::printf("\nwhere the time went (%.1f s of trial):\n%s", r.summary.duration_s,
                    r.profile.Table(r.wall_s, r.summary.duration_s).c_str());
        std::printf(
            "%.1fx real time, the whole trial, writing included (%.1f s of trial in "
            "%.2f s): wrote %s\n",
            r.RealTimeFactor(), r.summary.duration_s, r.wall_s, out.c_str());
        return 0;
      },
      file);
}

// Simulates several scenarios in parallel into OUT/<name>/ and writes OUT/summary.md.
int Batch(const std::vector<std::string>& files, const std::string& out, int threads, bool force) {
  lagr::pipeline::BatchResult r;
  try {
    r = lagr::pipeline::RunBatch(files, out, threads, force);
  } catch (const std::exception& e) {  // the summary could not be written
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  if (!r.load_errors.empty()) return 1;
  std::printf("%s", r.table.c_str());
  if (!r.ok()) return 1;
  std::printf("wrote %s\n", r.summary.c_str());
  return 0;
}

int Spectrogram(const std::vector<std::string>& logs, const std::string& signal,
                const std::string& out, double fmax, bool log_freq) {
  return Guarded([&] {
    lagr::report::SpectrogramOptions o;
    o.fmax_hz = fmax;
    o.log_freq = log_freq;
    lagr::report::WritePng(lagr::report::SpectrogramFigure(logs, signal, o), out);
    std::printf("wrote %s\n", out.c_str());
    return 0;
  });
}

int Listen(const std::string& log, const std::string& signal, const std::string& out) {
  return Guarded([&] {
    const auto info = lagr::report::WriteListenWav(log, signal, out);
    std::printf("wrote %s (%.1f s at 44.1 kHz, gain %+.1f dB)\n", out.c_str(), info.duration_s,
                info.gain_db);
    return 0;
  });
}

// Draws a stop's cloud on its image and reports how the points agree with the painted mask.
int Project(const std::string& log, int stop, const std::string& camera, const std::string& colour,
            bool on_mask, const std::string& out, bool check) {
  return Guarded([&] {
    if (check) {
      std::printf(
          "| stop | points | in image | hidden from the camera | mixed echoes | near a boundary | "
          "checked | agree | fraction |\n"
          "|---|---|---|---|---|---|---|---|---|\n");
      int64_t checked = 0, agree = 0;
      std::string mismatches;
      const lagr::regress::TruthVisibility vis(log);
      for (int s = 0; s < lagr::report::ExteroStops(log); ++s) {
        const auto v = vis.Visible(s, camera);
        const auto c = lagr::report::CheckProjection(log, s, camera, 3, &v);
        std::printf("| %d | %lld | %lld | %lld | %lld | %lld | %lld | %lld | %.4f |\n", s,
                    (long long)c.points, (long long)c.in_image, (long long)c.occluded,
                    (long long)c.off_surface, (long long)c.near_boundary, (long long)c.checked,
                    (long long)c.agree, c.Fraction());
        checked += c.checked;
        agree += c.agree;
        for (int a = 0; a < lagr::scenarios::kNumClasses; ++a)
          for (int b = 0; b <= lagr::scenarios::kNumClasses; ++b)
            if (a != b && c.confusion[a][b] > 0)
              mismatches +=
                  "stop " + std::to_string(s) + ": " + std::to_string(c.confusion[a][b]) + " " +
                  std::string(
                      lagr::scenarios::ClassName(static_cast<lagr::scenarios::TerrainClass>(a))) +
                  " points on " +
                  (b == lagr::scenarios::kNumClasses
                       ? std::string("no-class")
                       : std::string(lagr::scenarios::ClassName(
                             static_cast<lagr::scenarios::TerrainClass>(b)))) +
                  " pixels\n";
      }
      std::printf("| all | | | | | | %lld | %lld | %.4f |\n", (long long)checked, (long long)agree,
                  checked ? double(agree) / checked : 0.0);
      std::printf("\n%s", mismatches.c_str());
    }
    if (!out.empty()) {
      lagr::report::ProjectionOptions o;
      o.camera = camera;
      o.on_mask = on_mask;
      if (colour == "range")
        o.colour = lagr::report::PointColour::kRange;
      else if (colour != "class")
        throw std::runtime_error("--color must be class or range, got '" + colour + "'");
      const cv::Mat img = lagr::report::DrawProjection(log, stop, o);
      WritePngAtomic(img, out);
      std::printf("wrote %s\n", out.c_str());
    }
    return 0;
  });
}

// One self-contained HTML page for an output folder (report/html_report.h).
int Report(const std::string& dir, std::string out, const std::string& title, int max_px) {
  return Guarded([&] {
    if (out.empty()) out = (std::filesystem::path(dir) / "report.html").string();
    if (max_px < 16)
      throw std::runtime_error("--max-image-px must be at least 16, got " + std::to_string(max_px));
    const std::string html = lagr::report::HtmlReport(dir, {title, max_px});
    lagr::core::WriteFileAtomic(out, html);
    std::printf("wrote %s (%.1f MB)\n", out.c_str(), html.size() / 1e6);
    return 0;
  });
}

// ---- Registration: each Add* declares one subcommand, its options and its callback. ----
// CLI11 runs the callback of the subcommand given once its options are parsed and checked; the
// callback runs the command (inside Guarded where the command does not carry its own boundary)
// and stores the exit code that main returns. Option values live in a struct shared with the
// callback, so nothing outlives the App.

template <class Args>
std::shared_ptr<Args> Bind(CLI::App* sub, int& rc, std::function<int(const Args&)> run) {
  auto a = std::make_shared<Args>();
  sub->callback([&rc, a, run = std::move(run)] { rc = run(*a); });
  return a;
}

struct ValidateArgs {
  std::vector<std::string> files;
  bool experiment = false;
};
void AddValidate(CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand("validate", "check scenario files; exit 0 only if all are valid");
  auto a =
      Bind<ValidateArgs>(sub, rc, [](const auto& a) { return Validate(a.files, a.experiment); });
  sub->add_option("files", a->files, "scenario YAML files")->required();
  sub->add_flag("--experiment", a->experiment, "the files are experiment suites");
}

void AddSchema(CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand("schema", "print the reference of every scenario key (Markdown)");
  auto experiment = Bind<bool>(sub, rc, [](bool experiment) {
    std::cout << (experiment ? lagr::perception::ExperimentSuiteReferenceMarkdown()
                             : lagr::scenarios::ScenarioReferenceMarkdown());
    return 0;
  });
  sub->add_flag("--experiment", *experiment, "of every experiment-suite key instead");
}

struct SceneArgs {
  std::string file, png;
  int seed = -1;
};
void AddScene(CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand("scene", "generate a scenario's world and draw its top view");
  auto a = Bind<SceneArgs>(sub, rc, [](const auto& a) { return Scene(a.file, a.png, a.seed); });
  sub->add_option("scenario", a->file, "scenario YAML")->required();
  sub->add_option("--png", a->png, "write the top view here");
  sub->add_option("--seed", a->seed, "override the scenario's seed");
}

struct SimulateArgs {
  std::string file, out;
  int64_t seed = -1;
  bool force = false, no_extero = false;
  int threads = 0;
};
void AddSimulate(CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand("simulate", "simulate one scenario into a TrialLog folder");
  auto a = Bind<SimulateArgs>(sub, rc, [](const auto& a) {
    return Simulate(a.file, a.out, a.seed, a.force, a.threads, a.no_extero);
  });
  sub->add_option("scenario", a->file, "scenario YAML")->required();
  sub->add_option("--out", a->out, "TrialLog folder to create")->required();
  sub->add_option("--seed", a->seed, "override the scenario's seed");
  sub->add_flag("--force", a->force, "replace an existing folder");
  sub->add_option("--threads", a->threads, "signal-synthesis threads (default: all cores)");
  sub->add_flag("--no-extero", a->no_extero,
                "skip the lidar and the cameras (proprioception only)");
}

struct BatchArgs {
  std::vector<std::string> files;
  std::string out;
  int threads = 0;
  bool force = false;
};
void AddBatch(CLI::App& app, int& rc) {
  auto* sub =
      app.add_subcommand("batch", "simulate several scenarios in parallel into OUT/<name>/");
  auto a = Bind<BatchArgs>(sub, rc,
                           [](const auto& a) { return Batch(a.files, a.out, a.threads, a.force); });
  sub->add_option("scenarios", a->files, "scenario YAML files")->required();
  sub->add_option("--out", a->out, "parent folder")->required();
  sub->add_option("--threads", a->threads, "worker threads (default: all cores)");
  sub->add_flag("--force", a->force, "replace existing folders");
}

struct SignalArgs {
  std::vector<std::string> logs;
  std::string signal, out;
  double fmax = 0;
  bool log_freq = false;
};
struct ListenArgs {
  std::string log, signal, out;
};
void AddSignalCommands(CLI::App& app, int& rc) {
  auto* spec = app.add_subcommand(
      "spectrogram", "per-class spectrograms of a signal over TrialLogs (like thesis Fig. 5.1)");
  auto s = Bind<SignalArgs>(spec, rc, [](const auto& a) {
    return Spectrogram(a.logs, a.signal, a.out, a.fmax, a.log_freq);
  });
  spec->add_option("logs", s->logs, "TrialLog folders")->required();
  spec->add_option("--signal", s->signal, "signal name, e.g. vt500-bumper")->required();
  spec->add_option("--out", s->out, "PNG to write")->required();
  spec->add_option("--fmax", s->fmax, "highest frequency shown, Hz (default: min(Nyquist, 5 kHz))");
  spec->add_flag("--log-freq", s->log_freq, "logarithmic frequency axis");

  auto* listen =
      app.add_subcommand("listen", "write a signal as a normalised 44.1 kHz WAV to listen to");
  auto l =
      Bind<ListenArgs>(listen, rc, [](const auto& a) { return Listen(a.log, a.signal, a.out); });
  listen->add_option("log", l->log, "TrialLog folder")->required();
  listen->add_option("--signal", l->signal, "signal name")->required();
  listen->add_option("--out", l->out, "WAV to write")->required();

  auto* table =
      app.add_subcommand("signal-table", "per-class, per-locale statistics of a signal (Markdown)");
  auto t = Bind<SignalArgs>(table, rc, [](const auto& a) {
    return Guarded([&] {
      std::printf("%s", lagr::report::SignalTable(a.logs, a.signal).c_str());
      return 0;
    });
  });
  table->add_option("logs", t->logs, "TrialLog folders")->required();
  table->add_option("--signal", t->signal, "signal name")->required();
}

struct ProjectArgs {
  std::string log, camera = "left", colour = "class", out;
  int stop = 0;
  bool on_mask = false, check = false;
};
void AddProject(CLI::App& app, int& rc) {
  auto* sub =
      app.add_subcommand("project",
                         "draw a stop's lidar cloud on its camera image (like thesis Figs. "
                         "4.7-4.10); --check compares the points' classes with the painted masks");
  auto a = Bind<ProjectArgs>(sub, rc, [](const auto& a) {
    return Project(a.log, a.stop, a.camera, a.colour, a.on_mask, a.out, a.check);
  });
  sub->add_option("log", a->log, "TrialLog folder")->required();
  sub->add_option("--stop", a->stop, "stop index");
  sub->add_option("--camera", a->camera, "left or right");
  sub->add_option("--color", a->colour, "class (truth) or range");
  sub->add_flag("--on-mask", a->on_mask, "draw over the painted mask instead of the image");
  sub->add_option("--out", a->out, "PNG to write");
  sub->add_flag("--check", a->check, "print the agreement of every stop's points with the mask");
}

using lagr::tools::ExperimentArgs;
// The options every experiment command takes (one ExperimentArgs).
std::shared_ptr<ExperimentArgs> AddExperimentCommand(
    CLI::App& parent, int& rc, const std::string& name, const std::string& help,
    const std::string& selection_help, std::function<int(const ExperimentArgs&)> run) {
  auto* e = parent.add_subcommand(name, help);
  auto a = Bind<ExperimentArgs>(e, rc, [run = std::move(run)](const ExperimentArgs& a) {
    return Guarded([&] { return run(a); });
  });
  e->add_option("suite", a->suite_file, "experiment suite YAML")->required();
  e->add_option("--out", a->out_dir, "output folder")->required();
  if (!selection_help.empty()) e->add_option("--selection", a->selection_dir, selection_help);
  e->add_option("--cache", a->cache_dir,
                "cache of simulated locales (default: the suite's, else OUT/../cache)");
  e->add_option("--threads", a->threads, "worker threads (default: all cores)");
  e->add_flag("--force", a->force, "replace an existing output folder");
  return a;
}

void AddExperiments(CLI::App& app, int& rc) {
  AddExperimentCommand(
      app, rc, "select-sensors",
      "the learned sensor selection of thesis §5.6.1 (Table 5.9) over an experiment suite", "",
      lagr::tools::SelectSensors);
  auto* experiment = app.add_subcommand(
      "experiment", "run one of the thesis's experiments over an experiment suite");
  experiment->require_subcommand(1);
  AddExperimentCommand(
      *experiment, rc, "proprio",
      "train on the train locales, test on the test locale inside the path (thesis §7.1)",
      "take the sensors from this select-sensors output", lagr::tools::ExperimentProprio);
  AddExperimentCommand(*experiment, rc, "all",
                       "the proprio experiment, the vision floor, ceiling and self-supervision, "
                       "and thesis Tables 7.14-7.16",
                       "take the proprio sensors from this select-sensors output",
                       lagr::tools::ExperimentAll);
  for (const std::string which : {"floor", "ceiling", "selfsup"}) {
    AddExperimentCommand(
        *experiment, rc, which, "one vision experiment (thesis Table 7.1): " + which,
        "take the proprio sensors from this select-sensors output (selfsup)",
        [which](const ExperimentArgs& a) { return lagr::tools::ExperimentVision(a, which); });
  }
}

void AddImport(CLI::App& app, int& rc) {
  auto* import = app.add_subcommand("import", "convert a real robot dataset into TrialLogs");
  import->require_subcommand(1);
  auto* boreal = import->add_subcommand("borealtc",
                                        "BorealTC (Husky A200 IMU and wheel service CSVs) into "
                                        "one TrialLog per run (docs/borealtc.md)");
  auto a = Bind<lagr::tools::ImportArgs>(boreal, rc, [](const auto& a) {
    return Guarded([&] { return lagr::tools::ImportBorealTc(a); });
  });
  boreal
      ->add_option("dir", a->in_dir,
                   "the unpacked copy (terrain folders of imu_NN.csv, pro_NN.csv)")
      ->required();
  boreal->add_option("--out", a->out_dir, "output folder of the logs")->required();
  boreal->add_option("--threads", a->threads, "worker threads (default: all cores)");
  boreal->add_flag("--force", a->force, "replace an existing output folder");
}

using lagr::tools::RegistrationArgs;
// `own` adds the command's own arguments; the settings every registration command takes follow.
void AddRegistrationCommand(CLI::App& app, int& rc, const std::string& name,
                            const std::string& help,
                            const std::function<void(CLI::App*, RegistrationArgs&)>& own,
                            std::function<int(const RegistrationArgs&)> run) {
  auto* sub = app.add_subcommand(name, help);
  auto a = Bind<RegistrationArgs>(sub, rc, [run = std::move(run)](const RegistrationArgs& a) {
    return Guarded([&] { return run(a); });
  });
  own(sub, *a);
  sub->add_option("--suite", a->suite_file,
                  "take the vision and window settings from this experiment suite");
  sub->add_option("--threads", a->threads, "worker threads (default: all cores)");
}

void AddRegistration(CLI::App& app, int& rc) {
  AddRegistrationCommand(
      app, rc, "register",
      "register a log's footprints with its lidar points and left image; print per-stop counts "
      "and draw one stop (thesis Figs. 4.8-4.10)",
      [](CLI::App* sub, RegistrationArgs& a) {
        sub->add_option("log", a.logs, "TrialLog folder")->required()->expected(1);
        sub->add_option("--stop", a.stop, "stop drawn (index among the log's extero stops)");
        sub->add_option("--out", a.out, "PNG to write");
      },
      lagr::tools::Register);
  AddRegistrationCommand(
      app, rc, "registration-quality",
      "fraction of inside points whose footprint label is their true class (reads truth/), per "
      "log",
      [](CLI::App* sub, RegistrationArgs& a) {
        sub->add_option("logs", a.logs, "TrialLog folders")->required();
        sub->add_option("--figures", a.out, "folder for registration_<locale>.png (must exist)");
        sub->add_option("--stop", a.stop, "stop drawn in the figures");
      },
      lagr::tools::RegistrationQualityCommand);
  AddRegistrationCommand(
      app, rc, "terrain-map-quality",
      "a semantic terrain map (experiment all: terrain_map/*.yaml) against the true classes of "
      "its log's lidar points (reads truth/)",
      [](CLI::App* sub, RegistrationArgs& a) {
        sub->add_option("map", a.out, "terrain map YAML")->required();
        sub->add_option("log", a.logs, "the map's (test) TrialLog folder")->required()->expected(1);
      },
      lagr::tools::TerrainMapQualityCommand);
}

void AddRegress(CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand("regress",
                                 "run regression suites (docs/regression.md): expected vs "
                                 "measured, report.md, junit.xml; exit 1 on any failure");
  auto a = Bind<lagr::tools::RegressArgs>(
      sub, rc, [](const auto& a) { return Guarded([&] { return lagr::tools::Regress(a); }); });
  sub->add_option("suites", a->suites, "regression suite YAML files")->required();
  sub->add_option("--out", a->out_dir, "output folder")->required();
  sub->add_option("--threads", a->threads, "runs in parallel (default: all cores)");
}

struct ReportArgs {
  std::string dir, out, title;
  int max_px = 960;
};
void AddReport(CLI::App& app, int& rc) {
  auto* sub = app.add_subcommand(
      "report",
      "one self-contained HTML page of an output folder (a run, a suite, a sweep, the main job's "
      "out/default): every table, every figure, the scenario and seed of every log");
  auto a = Bind<ReportArgs>(sub, rc,
                            [](const auto& a) { return Report(a.dir, a.out, a.title, a.max_px); });
  sub->add_option("dir", a->dir, "the output folder")->required();
  sub->add_option("--out", a->out, "the page (default: DIR/report.html)");
  sub->add_option("--title", a->title, "the page's title (default: lagrsim report: <folder>)");
  sub->add_option("--max-image-px", a->max_px,
                  "wider figures are scaled down to this width (the full file is linked)");
}

// train-vae and the sweeps register beside their implementation (tools/*_commands.h); their
// callbacks are bound here.
void AddTrainVae(CLI::App& app, int& rc) {
  const auto vae = lagr::tools::AddTrainVaeCommand(app);
  vae.sub->callback(
      [&rc, a = vae.args] { rc = Guarded([&] { return lagr::tools::TrainVae(*a); }); });
}

void AddSweeps(CLI::App& app, int& rc) {
  const auto sweeps = lagr::tools::AddSweepCommands(app);
  for (CLI::App* sub : {sweeps.sweep, sweeps.point, sweeps.merge})
    sub->callback(
        [&rc, sweeps] { rc = Guarded([&] { return lagr::tools::DispatchSweep(sweeps); }); });
}

void AddEvaluate(CLI::App& app, int& rc) {
  const auto evaluate = lagr::tools::AddEvaluateCommands(app);
  for (CLI::App* sub : {evaluate.evaluate, evaluate.seed})
    sub->callback(
        [&rc, evaluate] { rc = Guarded([&] { return lagr::tools::DispatchEvaluate(evaluate); }); });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lagrsim: simulation testbed for self-supervised terrain perception"};
  app.require_subcommand(1);
  int rc = 2;  // set by the callback of the subcommand that ran
  AddValidate(app, rc);
  AddSchema(app, rc);
  AddScene(app, rc);
  AddSimulate(app, rc);
  AddBatch(app, rc);
  AddSignalCommands(app, rc);
  AddProject(app, rc);
  AddExperiments(app, rc);
  AddImport(app, rc);
  AddRegistration(app, rc);
  AddTrainVae(app, rc);
  AddRegress(app, rc);
  AddReport(app, rc);
  AddSweeps(app, rc);
  AddEvaluate(app, rc);
  CLI11_PARSE(app, argc, argv);
  return rc;
}
