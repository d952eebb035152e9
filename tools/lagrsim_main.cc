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
        std::printf("wrote %s (%.1f s of trial in %.2f s, writing included: %.1fx real time)\n",
                    out.c_str(), r.summary.duration_s, r.wall_s, r.RealTimeFactor());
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lagrsim: simulation testbed for self-supervised terrain perception"};
  app.require_subcommand(1);

  std::vector<std::string> validate_files;
  auto* validate =
      app.add_subcommand("validate", "check scenario files; exit 0 only if all are valid");
  validate->add_option("files", validate_files, "scenario YAML files")->required();
  bool validate_experiment = false;
  validate->add_flag("--experiment", validate_experiment, "the files are experiment suites");

  auto* schema =
      app.add_subcommand("schema", "print the reference of every scenario key (Markdown)");
  bool schema_experiment = false;
  schema->add_flag("--experiment", schema_experiment, "of every experiment-suite key instead");

  std::string scene_file, scene_png;
  int scene_seed = -1;
  auto* scene = app.add_subcommand("scene", "generate a scenario's world and draw its top view");
  scene->add_option("scenario", scene_file, "scenario YAML")->required();
  scene->add_option("--png", scene_png, "write the top view here");
  scene->add_option("--seed", scene_seed, "override the scenario's seed");

  std::string sim_file, sim_out;
  int64_t sim_seed = -1;
  bool sim_force = false;
  int sim_threads = 0;
  auto* simulate = app.add_subcommand("simulate", "simulate one scenario into a TrialLog folder");
  simulate->add_option("scenario", sim_file, "scenario YAML")->required();
  simulate->add_option("--out", sim_out, "TrialLog folder to create")->required();
  simulate->add_option("--seed", sim_seed, "override the scenario's seed");
  simulate->add_flag("--force", sim_force, "replace an existing folder");
  simulate->add_option("--threads", sim_threads, "signal-synthesis threads (default: all cores)");
  bool sim_no_extero = false;
  simulate->add_flag("--no-extero", sim_no_extero,
                     "skip the lidar and the cameras (proprioception only)");

  std::vector<std::string> batch_files;
  std::string batch_out;
  int batch_threads = 0;
  bool batch_force = false;
  auto* batch =
      app.add_subcommand("batch", "simulate several scenarios in parallel into OUT/<name>/");
  batch->add_option("scenarios", batch_files, "scenario YAML files")->required();
  batch->add_option("--out", batch_out, "parent folder")->required();
  batch->add_option("--threads", batch_threads, "worker threads (default: all cores)");
  batch->add_flag("--force", batch_force, "replace existing folders");

  std::vector<std::string> spec_logs;
  std::string spec_signal, spec_out;
  double spec_fmax = 0;
  bool spec_log = false;
  auto* spec = app.add_subcommand(
      "spectrogram", "per-class spectrograms of a signal over TrialLogs (like thesis Fig. 5.1)");
  spec->add_option("logs", spec_logs, "TrialLog folders")->required();
  spec->add_option("--signal", spec_signal, "signal name, e.g. vt500-bumper")->required();
  spec->add_option("--out", spec_out, "PNG to write")->required();
  spec->add_option("--fmax", spec_fmax,
                   "highest frequency shown, Hz (default: min(Nyquist, 5 kHz))");
  spec->add_flag("--log-freq", spec_log, "logarithmic frequency axis");

  std::string listen_log, listen_signal, listen_out;
  auto* listen =
      app.add_subcommand("listen", "write a signal as a normalised 44.1 kHz WAV to listen to");
  listen->add_option("log", listen_log, "TrialLog folder")->required();
  listen->add_option("--signal", listen_signal, "signal name")->required();
  listen->add_option("--out", listen_out, "WAV to write")->required();

  std::vector<std::string> table_logs;
  std::string table_signal;
  auto* table =
      app.add_subcommand("signal-table", "per-class, per-locale statistics of a signal (Markdown)");
  table->add_option("logs", table_logs, "TrialLog folders")->required();
  table->add_option("--signal", table_signal, "signal name")->required();

  std::string proj_log, proj_camera = "left", proj_colour = "class", proj_out;
  int proj_stop = 0;
  bool proj_mask = false, proj_check = false;
  auto* project =
      app.add_subcommand("project",
                         "draw a stop's lidar cloud on its camera image (like thesis Figs. "
                         "4.7-4.10); --check compares the points' classes with the painted masks");
  project->add_option("log", proj_log, "TrialLog folder")->required();
  project->add_option("--stop", proj_stop, "stop index");
  project->add_option("--camera", proj_camera, "left or right");
  project->add_option("--color", proj_colour, "class (truth) or range");
  project->add_flag("--on-mask", proj_mask, "draw over the painted mask instead of the image");
  project->add_option("--out", proj_out, "PNG to write");
  project->add_flag("--check", proj_check,
                    "print the agreement of every stop's points with the mask");

  lagr::tools::ExperimentArgs sel_args;
  auto* select = app.add_subcommand(
      "select-sensors",
      "the learned sensor selection of thesis §5.6.1 (Table 5.9) over an experiment suite");
  select->add_option("suite", sel_args.suite_file, "experiment suite YAML")->required();
  select->add_option("--out", sel_args.out_dir, "output folder")->required();
  select->add_option("--cache", sel_args.cache_dir,
                     "cache of simulated locales (default: the suite's, else OUT/../cache)");
  select->add_option("--threads", sel_args.threads, "worker threads (default: all cores)");
  select->add_flag("--force", sel_args.force, "replace an existing output folder");

  lagr::tools::ExperimentArgs exp_args;
  auto* experiment = app.add_subcommand(
      "experiment", "run one of the thesis's experiments over an experiment suite");
  experiment->require_subcommand(1);
  // Every experiment subcommand takes the same arguments (one ExperimentArgs).
  auto add_experiment = [&](const std::string& name, const std::string& help,
                            const std::string& selection_help) {
    auto* e = experiment->add_subcommand(name, help);
    e->add_option("suite", exp_args.suite_file, "experiment suite YAML")->required();
    e->add_option("--out", exp_args.out_dir, "output folder")->required();
    e->add_option("--selection", exp_args.selection_dir, selection_help);
    e->add_option("--cache", exp_args.cache_dir,
                  "cache of simulated locales (default: the suite's, else OUT/../cache)");
    e->add_option("--threads", exp_args.threads, "worker threads (default: all cores)");
    e->add_flag("--force", exp_args.force, "replace an existing output folder");
    return e;
  };
  auto* exp_proprio = add_experiment(
      "proprio",
      "train on the train locales, test on the test locale inside the path (thesis §7.1)",
      "take the sensors from this select-sensors output");

  lagr::tools::ImportArgs imp_args;
  auto* import = app.add_subcommand("import", "convert a real robot dataset into TrialLogs");
  import->require_subcommand(1);
  auto* imp_boreal = import->add_subcommand("borealtc",
                                            "BorealTC (Husky A200 IMU and wheel service CSVs) into "
                                            "one TrialLog per run (docs/borealtc.md)");
  imp_boreal
      ->add_option("dir", imp_args.in_dir,
                   "the unpacked copy (terrain folders of imu_NN.csv, pro_NN.csv)")
      ->required();
  imp_boreal->add_option("--out", imp_args.out_dir, "output folder of the logs")->required();
  imp_boreal->add_option("--threads", imp_args.threads, "worker threads (default: all cores)");
  imp_boreal->add_flag("--force", imp_args.force, "replace an existing output folder");

  auto* exp_all = add_experiment("all",
                                 "the proprio experiment, the vision floor, ceiling and "
                                 "self-supervision, and thesis Tables 7.14-7.16",
                                 "take the proprio sensors from this select-sensors output");

  std::vector<CLI::App*> exp_vision;
  for (const char* which : {"floor", "ceiling", "selfsup"}) {
    exp_vision.push_back(
        add_experiment(which, std::string("one vision experiment (thesis Table 7.1): ") + which,
                       "take the proprio sensors from this select-sensors output (selfsup)"));
  }

  lagr::tools::RegistrationArgs reg_args;
  auto* reg =
      app.add_subcommand("register",
                         "register a log's footprints with its lidar points and left image; print "
                         "per-stop counts and draw one stop (thesis Figs. 4.8-4.10)");
  reg->add_option("log", reg_args.logs, "TrialLog folder")->required()->expected(1);
  reg->add_option("--stop", reg_args.stop, "stop drawn (index among the log's extero stops)");
  reg->add_option("--out", reg_args.out, "PNG to write");
  reg->add_option("--suite", reg_args.suite_file,
                  "take the vision and window settings from this experiment suite");
  reg->add_option("--threads", reg_args.threads, "worker threads (default: all cores)");
  lagr::tools::RegistrationArgs regq_args;
  auto* regq = app.add_subcommand("registration-quality",
                                  "fraction of inside points whose footprint label is their true "
                                  "class (reads truth/), per log");
  regq->add_option("logs", regq_args.logs, "TrialLog folders")->required();
  regq->add_option("--figures", regq_args.out, "folder for registration_<locale>.png (must exist)");
  regq->add_option("--stop", regq_args.stop, "stop drawn in the figures");
  regq->add_option("--suite", regq_args.suite_file,
                   "take the vision and window settings from this experiment suite");
  regq->add_option("--threads", regq_args.threads, "worker threads (default: all cores)");

  lagr::tools::RegistrationArgs mapq_args;
  auto* mapq =
      app.add_subcommand("terrain-map-quality",
                         "a semantic terrain map (experiment all: terrain_map/*.yaml) against the "
                         "true classes of its log's lidar points (reads truth/)");
  mapq->add_option("map", mapq_args.out, "terrain map YAML")->required();
  mapq->add_option("log", mapq_args.logs, "the map's (test) TrialLog folder")
      ->required()
      ->expected(1);
  mapq->add_option("--suite", mapq_args.suite_file,
                   "take the vision and window settings from this experiment suite");
  mapq->add_option("--threads", mapq_args.threads, "worker threads (default: all cores)");

  const auto train_vae = lagr::tools::AddTrainVaeCommand(app);

  lagr::tools::RegressArgs rg_args;
  auto* rg = app.add_subcommand("regress",
                                "run regression suites (docs/regression.md): expected vs measured, "
                                "report.md, junit.xml; exit 1 on any failure");
  rg->add_option("suites", rg_args.suites, "regression suite YAML files")->required();
  rg->add_option("--out", rg_args.out_dir, "output folder")->required();
  rg->add_option("--threads", rg_args.threads, "runs in parallel (default: all cores)");

  std::string report_dir, report_out, report_title;
  int report_px = 960;
  auto* report = app.add_subcommand(
      "report",
      "one self-contained HTML page of an output folder (a run, a suite, a sweep, the main job's "
      "out/default): every table, every figure, the scenario and seed of every log");
  report->add_option("dir", report_dir, "the output folder")->required();
  report->add_option("--out", report_out, "the page (default: DIR/report.html)");
  report->add_option("--title", report_title,
                     "the page's title (default: lagrsim report: <folder>)");
  report->add_option("--max-image-px", report_px,
                     "wider figures are scaled down to this width (the full file is linked)");

  const auto sweeps = lagr::tools::AddSweepCommands(app);
  const auto evaluate = lagr::tools::AddEvaluateCommands(app);

  CLI11_PARSE(app, argc, argv);
  if (*report) return Report(report_dir, report_out, report_title, report_px);
  if (const int rc = Guarded([&] { return lagr::tools::DispatchSweep(sweeps); }); rc != -1)
    return rc;
  if (const int rc = Guarded([&] { return lagr::tools::DispatchEvaluate(evaluate); }); rc != -1)
    return rc;
  if (*train_vae.sub) return Guarded([&] { return lagr::tools::TrainVae(*train_vae.args); });
  if (*rg) return Guarded([&] { return lagr::tools::Regress(rg_args); });
  if (*imp_boreal) return Guarded([&] { return lagr::tools::ImportBorealTc(imp_args); });
  if (*mapq) return Guarded([&] { return lagr::tools::TerrainMapQualityCommand(mapq_args); });
  for (auto* e : exp_vision)
    if (*e) return Guarded([&] { return lagr::tools::ExperimentVision(exp_args, e->get_name()); });
  if (*exp_all) return Guarded([&] { return lagr::tools::ExperimentAll(exp_args); });
  if (*reg) return Guarded([&] { return lagr::tools::Register(reg_args); });
  if (*regq) return Guarded([&] { return lagr::tools::RegistrationQualityCommand(regq_args); });
  if (*project)
    return Project(proj_log, proj_stop, proj_camera, proj_colour, proj_mask, proj_out, proj_check);
  if (*select) return Guarded([&] { return lagr::tools::SelectSensors(sel_args); });
  if (*exp_proprio) return Guarded([&] { return lagr::tools::ExperimentProprio(exp_args); });
  if (*table)
    return Guarded([&] {
      std::printf("%s", lagr::report::SignalTable(table_logs, table_signal).c_str());
      return 0;
    });
  if (*spec) return Spectrogram(spec_logs, spec_signal, spec_out, spec_fmax, spec_log);
  if (*listen) return Listen(listen_log, listen_signal, listen_out);
  if (*simulate)
    return Simulate(sim_file, sim_out, sim_seed, sim_force, sim_threads, sim_no_extero);
  if (*batch) return Batch(batch_files, batch_out, batch_threads, batch_force);
  if (*scene) return Scene(scene_file, scene_png, scene_seed);
  if (*validate) return Validate(validate_files, validate_experiment);
  if (*schema) {
    std::cout << (schema_experiment ? lagr::perception::ExperimentSuiteReferenceMarkdown()
                                    : lagr::scenarios::ScenarioReferenceMarkdown());
    return 0;
  }
  return 2;
}
