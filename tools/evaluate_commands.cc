#include "tools/evaluate_commands.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/atomic_file.h"
#include "core/config_io.h"
#include "core/executable.h"
#include "core/format.h"
#include "core/progress.h"
#include "core/rng.h"
#include "evaluate/summary.h"
#include "evaluate/unit.h"
#include "evaluate/world.h"
#include "perception/experiment_suite.h"
#include "perception/vae_plugin.h"
#include "perception/vision_experiment.h"
#include "pipeline/simulate.h"
#include "regress/registration_quality.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "sweep/pool.h"
#include "tools/experiment_commands.h"
#include "tools/vae_commands.h"

namespace lagr::tools {
namespace fs = std::filesystem;
using evaluate::Metrics;
using evaluate::Unit;

namespace {

// The suite and its locales' scenarios, loaded and checked before anything runs.
struct Plan {
  perception::ExperimentSuite suite;
  struct Locale {
    std::string name, role, file;
    scenarios::Scenario base;
    scenarios::SuiteSpec sensors;
  };
  std::vector<Locale> locales;
};

Plan LoadPlan(const EvaluateArgs& a) {
  Plan p;
  // Loaded by absolute path, so the parent and its children see the same paths (and hashes).
  p.suite = perception::LoadExperimentSuite(fs::absolute(a.suite_file).lexically_normal());
  for (size_t i = 0; i < p.suite.locales.size(); ++i) {
    const auto& l = p.suite.locales[i];
    if (l.role == "unused") continue;
    if (l.scenario.empty())
      throw std::runtime_error(a.suite_file + ": error: locales[" + std::to_string(i) + "] (" +
                               l.name +
                               "): evaluate simulates every locale at each seed; name it by "
                               "scenario, not by log");
    Plan::Locale loc{l.name, l.role, l.scenario, {}, {}};
    loc.base = scenarios::LoadScenario(l.scenario, &loc.sensors);
    p.locales.push_back(std::move(loc));
  }
  return p;
}

void CheckArgs(const EvaluateArgs& a) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("evaluate: " + m); };
  if (a.seeds < 1) bad("--seeds must be at least 1, got " + std::to_string(a.seeds));
  if (a.jobs < 1) bad("--jobs must be at least 1, got " + std::to_string(a.jobs));
  if (a.threads < 0) bad("--threads must be at least 0, got " + std::to_string(a.threads));
  if (!a.control.empty() && a.control != evaluate::kNuisanceOff)
    bad("--control must be nuisance-off, got '" + a.control + "'");
  if (a.features != "vae" && a.features != "rgb" && a.features != "gabor" &&
      a.features != "gabor_rgb")
    bad("--features must be vae, rgb, gabor or gabor_rgb, got '" + a.features + "'");
  if (a.vision_seeds < -1 || a.vision_seeds > a.seeds)
    bad("--vision-seeds must be in [0, --seeds], got " + std::to_string(a.vision_seeds));
  if (a.proprio_only && a.vision_seeds > 0)
    bad("--proprio-only runs no vision: --vision-seeds must be 0 with it");
  if ((a.vae_patches != -1 && a.vae_patches < 100) || (a.vae_epochs != -1 && a.vae_epochs < 1))
    bad("--vae-patches must be at least 100 and --vae-epochs at least 1");
}

// The control runs the selection and the proprio experiment only (no lidar, cameras,
// registration or vision), as does every unit with --proprio-only.
bool UnitProprioOnly(const EvaluateArgs& a, const Unit& u) {
  return a.proprio_only || u.variant != evaluate::kDefault;
}

// A locale's world in unit `u`: the seed's draw, the variant, and no extero when proprio-only.
scenarios::Scenario UnitWorld(const Plan::Locale& l, const EvaluateArgs& a, const Unit& u) {
  scenarios::Scenario sc = evaluate::VariantWorld(l.base, u.variant, u.seed);
  if (UnitProprioOnly(a, u)) sc.lidar.enabled = sc.cameras.enabled = false;
  return sc;
}

int VisionSeeds(const EvaluateArgs& a) {
  if (a.proprio_only) return 0;
  return a.vision_seeds < 0 ? a.seeds : a.vision_seeds;
}

std::vector<Unit> Units(const EvaluateArgs& a) {
  std::vector<Unit> u;
  for (int s = 1; s <= a.seeds; ++s) {
    u.push_back({evaluate::kDefault, s, s <= VisionSeeds(a)});
    if (!a.control.empty()) u.push_back({a.control, s, false});
  }
  return u;
}

// Everything a unit's results depend on: the simulator binary (core/executable.h), the settings,
// the suite and every locale's world at the unit's seed (the scenario and its sensor suite, every
// field).
std::string UnitConfig(const Plan& p, const EvaluateArgs& a, const Unit& u) {
  std::ostringstream o;
  o << "lagrsim evaluate unit v1\nvariant " << u.variant << "\nseed " << u.seed << "\nvision "
    << u.vision << "\nfeatures " << a.features << "\nvae " << a.vae_patches << " " << a.vae_epochs
    << "\nproprio_only " << UnitProprioOnly(a, u) << "\n"
    << core::ToYaml(p.suite) << "\n";
  for (const auto& l : p.locales)
    o << l.name << " " << l.role << "\n"
      << scenarios::ScenarioToYaml(UnitWorld(l, a, u)) << "\n"
      << core::ToYaml(l.sensors) << "\n";
  o << "simulator " << core::ExecutableIdentity() << "\n";  // a rebuilt lagrsim redoes units
  return core::Hex64(core::HashName(o.str()));
}

int UnitThreads(const EvaluateArgs& a) {
  if (a.threads > 0) return a.threads;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, a.jobs));
}

// ---- one unit -------------------------------------------------------------------------------

std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error(p.string() + ": error: cannot read");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> row;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) row.push_back(cell);
    if (!line.empty() && line.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

std::string Num(const std::string& v) { return v.empty() ? "NA" : core::General(std::stod(v), 10); }

// Table 5.9: the winner, whether it is a microphone (air) plus a vibration sensor (solid), and
// the baseline alone at the first window length.
void SelectionMetrics(const fs::path& dir, const Plan& p, Metrics& m) {
  const auto rows = ReadCsv(dir / "selection.csv");
  if (rows.size() < 2 || rows[1].size() < 4)
    throw std::runtime_error((dir / "selection.csv").string() + ": error: no runs");
  const auto& best = rows[1];
  std::string sensors = best[1];
  std::map<std::string, std::string> medium;
  for (const auto& t : p.locales.front().sensors.types)
    for (const auto& s : p.locales.front().sensors.sensors)
      if (s.type == t.name) medium[s.name] = t.medium;
  int air = 0, solid = 0;
  std::stringstream ss(sensors);
  std::string name;
  while (std::getline(ss, name, '+')) (medium[name] == "air" ? air : solid) += 1;
  std::replace(sensors.begin(), sensors.end(), '+', ' ');
  m.push_back({"selection.best.min_of_min", Num(best[3])});
  m.push_back({"selection.best.sensors", sensors});
  m.push_back({"selection.best.window_s", core::Fixed(std::stod(best[2]), 2)});
  m.push_back({"selection.best.mic_plus_vibration", air == 1 && solid == 1 ? "1" : "0"});
  const std::string& base = p.suite.selection.baseline;
  const double w0 = p.suite.selection.window_s.front();
  for (size_t r = 1; r < rows.size(); ++r)
    if (rows[r].size() >= 4 && rows[r][1] == base && std::abs(std::stod(rows[r][2]) - w0) < 1e-9) {
      m.push_back({"selection.baseline.min_of_min", Num(rows[r][3])});
      m.push_back({"selection.baseline.rank", rows[r][0]});
    }
}

// proprio_metrics.csv: per class and mean recall, mean normalised precision, min of min.
void ProprioMetrics(const fs::path& dir, Metrics& m) {
  for (const auto& r : ReadCsv(dir / "proprio_metrics.csv")) {
    if (r.size() < 6 || r[0] == "class") continue;
    if (r[0] == "mean") {
      m.push_back({"proprio.recall.mean", Num(r[3])});
      m.push_back({"proprio.norm_precision.mean", Num(r[5])});
    } else if (r[0] == "min_of_min") {
      m.push_back({"proprio.min_of_min", Num(r[3])});
    } else if (r[0] != "min") {
      m.push_back({"proprio.recall." + r[0], Num(r[3])});
    }
  }
}

// tables/recall.csv and normalised_precision.csv (Tables 7.14, 7.15): the vision columns.
void VisionMetrics(const fs::path& tables, Metrics& m) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"recall", "recall.csv"}, {"norm_precision", "normalised_precision.csv"}};
  for (const auto& [what, file] : files) {
    const auto rows = ReadCsv(tables / file);
    if (rows.empty()) throw std::runtime_error((tables / file).string() + ": error: empty");
    const auto& head = rows[0];
    const std::map<std::string, std::string> col = {
        {"vision floor", "floor"}, {"self-sup", "selfsup"}, {"vision ceiling", "ceiling"}};
    for (size_t c = 1; c < head.size(); ++c) {
      if (!col.count(head[c])) continue;
      const std::string e = col.at(head[c]);
      for (size_t r = 1; r < rows.size(); ++r) {
        if (rows[r].size() <= c) continue;
        const std::string cls = rows[r][0] == "average" ? "mean" : rows[r][0];
        if (what == "norm_precision" && cls != "mean") continue;
        m.push_back({e + "." + what + "." + cls, Num(rows[r][c])});
      }
    }
  }
}

// Registration quality of every locale (regress/registration_quality.h): against the part the
// ray hit, and against the scene's class map at the point's (x, y).
void RegistrationMetrics(const fs::path& dir, const Plan& p, const EvaluateArgs& a, Metrics& m) {
  std::vector<regress::RegistrationQuality> qs;
  for (const auto& l : p.locales) {
    const auto v = perception::LoadVisionLocale(l.name, "", (dir / "logs" / l.name).string(),
                                                p.suite.vision, p.suite.proprio.window_s,
                                                p.suite.pipeline.overlap, nullptr, UnitThreads(a));
    qs.push_back(regress::MeasureRegistration(v));
  }
  core::WriteFileAtomic(dir / "registration_quality.md", regress::RegistrationQualityMarkdown(qs));
  double qmin = 1, mmin = 1, qsum = 0, msum = 0;
  for (const auto& q : qs) {
    m.push_back({"registration.quality." + q.locale, core::General(q.Fraction(), 10)});
    m.push_back({"registration.class_map." + q.locale, core::General(q.MapFraction(), 10)});
    qmin = std::min(qmin, q.Fraction()), mmin = std::min(mmin, q.MapFraction());
    qsum += q.Fraction(), msum += q.MapFraction();
  }
  const double n = static_cast<double>(qs.size());
  m.push_back({"registration.quality.mean", core::General(qsum / n, 10)});
  m.push_back({"registration.quality.min", core::General(qmin, 10)});
  m.push_back({"registration.class_map.mean", core::General(msum / n, 10)});
  m.push_back({"registration.class_map.min", core::General(mmin, 10)});
}

// A locale's trial at this seed did not complete (a world outcome, e.g. the robot held until
// trial.max_duration_s): the unit records it as its result instead of failing.
struct SimulationFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The seed's locales, simulated into dir/logs/<name>/, and the suite over them.
fs::path SimulateUnit(const Plan& p, const EvaluateArgs& a, const Unit& u, const fs::path& dir) {
  perception::ExperimentSuite suite = p.suite;
  suite.seed = static_cast<uint64_t>(u.seed);
  suite.cache_dir.clear();
  for (auto& l : suite.locales) {
    const auto it = std::find_if(p.locales.begin(), p.locales.end(),
                                 [&](const Plan::Locale& x) { return x.name == l.name; });
    if (it == p.locales.end()) continue;  // unused
    const scenarios::Scenario sc = UnitWorld(*it, a, u);
    const fs::path log = dir / "logs" / l.name;
    core::Progress prog(evaluate::UnitId(u) + " " + l.name, "s simulated", 25);
    try {
      pipeline::SimulateToLog(
          sc, sc.suite.empty() ? nullptr : &it->sensors, log.string(), true,
          [&](double t, double e) { prog.Update(t, e); }, UnitThreads(a));
    } catch (const std::exception& e) {
      throw SimulationFailed(l.name + ": " + e.what());
    }
    prog.Done();
    l.scenario.clear();
    l.log = fs::absolute(log).string();
  }
  std::erase_if(suite.locales, [](const perception::SuiteLocale& l) { return l.role == "unused"; });
  const fs::path file = dir / "suite.yaml";
  core::WriteFileAtomic(file, core::ToYaml(suite));
  if (u.vision) {
    // The vision experiments' suite: the same with the patch features (and the VAE to be
    // trained, which the loader requires to exist: written before it is read).
    suite.vision.features = a.features;
    if (a.features == "vae")
      suite.vision.vae_model = fs::absolute(dir / "vae" / "vae.model").string();
    core::WriteFileAtomic(dir / "vision_suite.yaml", core::ToYaml(suite));
  }
  return file;
}

int EvaluateSeed(const EvaluateArgs& a) {
  const Plan p = LoadPlan(a);
  const Unit u{a.variant, a.seed, a.vision};
  const fs::path dir = evaluate::UnitDir(a.out_dir, u);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string config = UnitConfig(p, a, u);
  fs::path suite;
  try {
    suite = SimulateUnit(p, a, u, dir);
  } catch (const SimulationFailed& e) {
    std::string why = e.what();
    std::replace(why.begin(), why.end(), '\t', ' ');
    std::replace(why.begin(), why.end(), '\n', ' ');
    std::fprintf(stderr, "evaluate: %s: the world did not simulate: %s\n",
                 evaluate::UnitId(u).c_str(), why.c_str());
    evaluate::WriteUnitResult(dir, evaluate::UnitId(u), config, {{"unit.failed", why}});
    return 0;
  }
  ExperimentArgs e;
  e.suite_file = suite.string();
  e.threads = UnitThreads(a);
  e.out_dir = (dir / "selection").string();
  SelectSensors(e);
  e.selection_dir = e.out_dir;
  Metrics m;
  SelectionMetrics(dir / "selection", p, m);
  if (u.vision) {
    if (a.features == "vae") {
      TrainVaeArgs v;
      v.suite_file = suite.string();
      v.out_dir = (dir / "vae").string();
      v.patches = a.vae_patches;
      v.epochs = a.vae_epochs;
      v.threads = e.threads;
      TrainVae(v);
    }
    e.out_dir = (dir / "experiments").string();
    e.suite_file = (dir / "vision_suite.yaml").string();
    ExperimentAll(e);
    ProprioMetrics(dir / "experiments" / "proprio", m);
    VisionMetrics(dir / "experiments" / "tables", m);
  } else {
    e.out_dir = (dir / "proprio").string();
    ExperimentProprio(e);
    ProprioMetrics(dir / "proprio", m);
  }
  if (!UnitProprioOnly(a, u)) RegistrationMetrics(dir, p, a, m);
  evaluate::WriteUnitResult(dir, evaluate::UnitId(u), config, m);
  return 0;
}

// ---- the whole evaluation -------------------------------------------------------------------

std::vector<std::string> UnitArgv(const EvaluateArgs& a, const Unit& u) {
  std::vector<std::string> v = {fs::read_symlink("/proc/self/exe").string(),
                                "evaluate-seed",
                                fs::absolute(a.suite_file).lexically_normal().string(),
                                "--out",
                                fs::absolute(a.out_dir).string(),
                                "--variant",
                                u.variant,
                                "--seed",
                                std::to_string(u.seed),
                                "--threads",
                                std::to_string(UnitThreads(a)),
                                "--features",
                                a.features};
  if (a.vae_patches >= 0) v.insert(v.end(), {"--vae-patches", std::to_string(a.vae_patches)});
  if (a.vae_epochs >= 0) v.insert(v.end(), {"--vae-epochs", std::to_string(a.vae_epochs)});
  if (u.vision) v.push_back("--vision");
  if (a.proprio_only) v.push_back("--proprio-only");
  return v;
}

void WriteTables(const EvaluateArgs& a, const std::vector<Unit>& units) {
  std::vector<evaluate::SeedResult> r;
  for (const auto& u : units)
    r.push_back({u, evaluate::ReadUnitResult(evaluate::UnitDir(a.out_dir, u))});
  evaluate::EvaluationInfo info;
  info.suite = a.suite_file;
  info.seeds = a.seeds;
  info.vision_seeds = VisionSeeds(a);
  info.features = a.features;
  if (a.features == "vae") {
    const auto suite = perception::LoadExperimentSuite(a.suite_file);
    info.vae = std::to_string(a.vae_patches >= 0 ? a.vae_patches : suite.vae.patches) +
               " patches x " + std::to_string(a.vae_epochs >= 0 ? a.vae_epochs : suite.vae.epochs) +
               " epochs";
  }
  info.variants = {evaluate::kDefault};
  if (!a.control.empty()) info.variants.push_back(a.control);
  const fs::path out(a.out_dir);
  const std::string md = evaluate::EvaluationMarkdown(r, info);
  core::WriteFileAtomic(out / "evaluation_seeds.csv", evaluate::EvaluationSeedsCsv(r));
  core::WriteFileAtomic(out / "evaluation.csv", evaluate::EvaluationCsv(r));
  core::WriteFileAtomic(out / "evaluation.md", md);
  std::printf("%s\nwrote %s/evaluation.md, evaluation.csv, evaluation_seeds.csv\n", md.c_str(),
              a.out_dir.c_str());
}

int Evaluate(const EvaluateArgs& a) {
  CheckArgs(a);
  const Plan p = LoadPlan(a);
  if (a.features == "vae" && VisionSeeds(a) > 0) perception::VaePlugin();  // fails early
  const auto units = Units(a);
  fs::create_directories(fs::path(a.out_dir) / "logs");
  std::vector<sweep::Child> todo;
  std::vector<Unit> todo_units;
  std::map<std::string, std::string> configs;
  for (const auto& u : units) {
    const std::string id = evaluate::UnitId(u);
    configs[id] = UnitConfig(p, a, u);
    const std::string why = evaluate::UnitNotDone(evaluate::UnitDir(a.out_dir, u), id, configs[id]);
    if (why.empty()) continue;
    if (fs::exists(evaluate::UnitDir(a.out_dir, u)))
      std::fprintf(stderr, "evaluate: redoing %s: %s\n", id.c_str(), why.c_str());
    std::string log_name = id;
    std::replace(log_name.begin(), log_name.end(), '/', '_');
    todo.push_back(
        {id, UnitArgv(a, u), (fs::path(a.out_dir) / "logs" / (log_name + ".txt")).string()});
    todo_units.push_back(u);
  }
  std::fprintf(stderr, "evaluate: %zu units (%d seeds), %zu done, %zu to run on %d jobs\n",
               units.size(), a.seeds, units.size() - todo.size(), todo.size(), a.jobs);
  // Not done: the marker's reason and the last line of the unit's log (its error).
  const auto check = [&](size_t i) -> std::string {
    const Unit& u = todo_units[i];
    const std::string id = evaluate::UnitId(u);
    std::string why = evaluate::UnitNotDone(evaluate::UnitDir(a.out_dir, u), id, configs.at(id));
    if (why.empty()) return why;
    std::ifstream log(todo[i].log);
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty() && line.find('\r') == std::string::npos) last = line;
    return last.empty() ? why : why + ": " + last;
  };
  const auto failed = sweep::RunChildren(todo, a.jobs, {"evaluate", "unit", "evaluate"}, check);
  if (!failed.empty()) {
    for (const char* f : {"evaluation.md", "evaluation.csv", "evaluation_seeds.csv"})
      fs::remove(fs::path(a.out_dir) / f);
    for (const auto& f : failed)
      std::fprintf(stderr, "evaluate: %s not done: %s (log: %s/logs/)\n", f.id.c_str(),
                   f.reason.c_str(), a.out_dir.c_str());
    std::fprintf(stderr, "evaluate: %zu of %zu units not done; rerun to redo them\n", failed.size(),
                 units.size());
    return 1;
  }
  WriteTables(a, units);
  return 0;
}

}  // namespace

EvaluateCommands AddEvaluateCommands(CLI::App& app) {
  EvaluateCommands c{nullptr, nullptr, std::make_shared<EvaluateArgs>()};
  EvaluateArgs& a = *c.args;
  c.evaluate = app.add_subcommand(
      "evaluate",
      "the selection, proprio, vision and registration results over N seeds of every locale, "
      "mean and spread beside the thesis (docs/evaluation.md)");
  c.seed = app.add_subcommand("evaluate-seed", "one unit of evaluate (its child processes)");
  c.seed->group("");
  for (CLI::App* s : {c.evaluate, c.seed}) {
    s->add_option("suite", a.suite_file, "experiment suite YAML (locales named by scenario)")
        ->required();
    s->add_option("--out", a.out_dir, "output folder")->required();
    s->add_option("--threads", a.threads, "threads per unit (default: cores / jobs)");
    s->add_option("--features", a.features,
                  "patch features of the vision experiments: vae "
                  "(default), rgb, gabor or gabor_rgb");
    s->add_option("--vae-patches", a.vae_patches,
                  "VAE training patches (default: the suite's vae.patches)");
    s->add_option("--vae-epochs", a.vae_epochs, "VAE epochs (default: the suite's vae.epochs)");
    s->add_flag("--proprio-only", a.proprio_only,
                "no lidar, cameras, registration or vision: selection and proprio only");
  }
  c.evaluate->add_option("--seeds", a.seeds, "evaluation seeds 1..N (default 5)");
  c.evaluate->add_option("--jobs", a.jobs, "units in parallel (default 1)");
  c.evaluate->add_option("--control", a.control,
                         "also run the control: nuisance-off (docs/evaluation.md)");
  c.evaluate->add_option("--vision-seeds", a.vision_seeds,
                         "vision experiments on the first K seeds of the default variant "
                         "(default: all)");
  c.seed->add_option("--variant", a.variant, "default or nuisance-off");
  c.seed->add_option("--seed", a.seed, "evaluation seed");
  c.seed->add_flag("--vision", a.vision, "run the vision experiments");
  return c;
}

int DispatchEvaluate(const EvaluateCommands& c) {
  if (*c.evaluate) return Evaluate(*c.args);
  if (*c.seed) return EvaluateSeed(*c.args);
  return -1;
}

}  // namespace lagr::tools
