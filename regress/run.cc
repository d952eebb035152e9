#include "regress/run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include "core/atomic_file.h"
#include "core/format.h"
#include "core/parallel.h"
#include "pipeline/simulate.h"
#include "regress/experiment_metrics.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "triallog/trial_log.h"

namespace lagr::regress {
namespace fs = std::filesystem;
namespace {

// One case x seed to run.
struct Run {
  const RegressionSuite* suite = nullptr;
  const Case* c = nullptr;
  uint64_t seed = 0;  ///< scenario cases: the seed; log cases: read from the log
  scenarios::Scenario scenario;
  scenarios::SuiteSpec sensors;
};

std::vector<Run> PlanRuns(const std::vector<RegressionSuite>& suites) {
  std::vector<Run> runs;
  std::vector<core::Diagnostic> bad;
  for (const auto& s : suites)
    for (const auto& c : s.cases) {
      if (!c.log.empty() || !c.experiment.empty()) {
        runs.push_back(Run{&s, &c, 0, {}, {}});
        continue;
      }
      Run base{&s, &c, 0, {}, {}};
      try {
        base.scenario = scenarios::LoadScenario(c.scenario, &base.sensors);
      } catch (const core::ConfigError& e) {
        bad.insert(bad.end(), e.diagnostics().begin(), e.diagnostics().end());
        continue;
      }
      if (c.no_extero) {
        base.scenario.lidar.enabled = false;
        base.scenario.cameras.enabled = false;
      }
      for (uint64_t seed : c.seeds) {
        runs.push_back(base);
        runs.back().seed = seed;
        runs.back().scenario.seed = seed;
      }
    }
  if (!bad.empty()) throw core::ConfigError(bad);
  return runs;
}

std::vector<std::string> Metrics(const Case& c) {
  std::vector<std::string> m;
  for (const auto& e : c.expect) m.push_back(e.metric);
  return m;
}

// Simulates (scenario cases) or reads (log cases) one run, or runs an experiment case (its
// locales simulated into out_dir/cache/ when they are scenarios), and checks its bounds.
std::vector<Check> DoRun(Run& run, const std::string& out_dir, int threads) {
  std::string dir = run.c->log;
  std::optional<SimFacts> sim;
  std::map<std::string, Measured> measured;
  std::string error;
  try {
    if (!run.c->experiment.empty()) {
      measured = MeasureExperiment(run.c->experiment, Metrics(*run.c),
                                   (fs::path(out_dir) / "cache").string(), threads);
    } else if (dir.empty()) {
      dir = (fs::path(out_dir) / "runs" / run.suite->name / run.c->name /
             ("seed_" + std::to_string(run.seed)))
                .string();
      fs::create_directories(fs::path(dir).parent_path());
      const auto& sc = run.scenario;
      const auto r = pipeline::SimulateToLog(sc, sc.suite.empty() ? nullptr : &run.sensors, dir,
                                             true, nullptr, 1);
      sim = SimFacts{r.summary.final_drive_m};
    } else {
      run.seed = triallog::ReadTrialLog(dir).seed;
    }
    if (run.c->experiment.empty()) measured = MeasureLog(dir, Metrics(*run.c), sim);
  } catch (const std::exception& e) {
    error = e.what();
  }
  std::vector<Check> checks;
  for (const auto& e : run.c->expect) {
    Check k{run.suite->name, run.c->name, run.seed, e.metric, e.Describe(), "", false};
    Measured m;
    if (!error.empty())
      m.error = error;
    else
      m = measured.at(e.metric);
    k.measured = m.Show();
    k.pass = Satisfies(e, m);
    checks.push_back(k);
  }
  return checks;
}

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      case '\n':
        o += "&#10;";
        break;
      default:
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\t') o += ch;
    }
  }
  return o;
}

std::string Cell(std::string s) {
  for (auto& ch : s)
    if (ch == '|' || ch == '\n') ch = ' ';
  return s;
}

}  // namespace

int RegressResult::Failures() const {
  int n = 0;
  for (const auto& c : checks) n += !c.pass;
  return n;
}

bool Satisfies(const Expectation& e, const Measured& m) {
  if (!m.ok) return false;
  if (m.text) {
    if (e.has_equals) return m.str == e.equals;
    for (const auto& v : e.one_of)
      if (m.str == v) return true;
    return false;
  }
  if (!std::isfinite(m.value)) return false;
  if (e.has_equals) {
    const double want = std::strtod(e.equals.c_str(), nullptr);
    return std::fabs(m.value - want) <= 1e-9 * std::max(1.0, std::fabs(want));
  }
  return (!e.has_min || m.value >= e.min) && (!e.has_max || m.value <= e.max);
}

RegressResult RunSuites(const std::vector<RegressionSuite>& suites, const std::string& out_dir,
                        int threads, bool verbose) {
  std::vector<Run> runs = PlanRuns(suites);
  std::vector<std::vector<Check>> per_run(runs.size());
  std::mutex io;
  int done = 0;
  auto report = [&](size_t i) {
    if (!verbose) return;
    int fails = 0;
    for (const auto& c : per_run[i]) fails += !c.pass;
    std::lock_guard<std::mutex> lock(io);
    std::fprintf(stderr, "[%d/%zu] %s/%s seed %llu: %s\n", ++done, runs.size(),
                 runs[i].suite->name.c_str(), runs[i].c->name.c_str(),
                 static_cast<unsigned long long>(runs[i].seed),
                 fails ? (std::to_string(fails) + " failed").c_str() : "ok");
  };
  // Trials one per worker; then each experiment case alone with every worker (the selection
  // and the experiments spread their own work).
  std::vector<size_t> trials, experiments;
  for (size_t i = 0; i < runs.size(); ++i)
    (runs[i].c->experiment.empty() ? trials : experiments).push_back(i);
  core::ParallelFor(static_cast<int64_t>(trials.size()), threads, [&](int64_t k, int) {
    per_run[trials[k]] = DoRun(runs[trials[k]], out_dir, 1);
    report(trials[k]);
  });
  for (size_t i : experiments) {
    if (verbose)
      std::fprintf(stderr, "[regress] %s/%s: running the experiment suite %s\n",
                   runs[i].suite->name.c_str(), runs[i].c->name.c_str(),
                   runs[i].c->experiment.c_str());
    per_run[i] = DoRun(runs[i], out_dir, threads);
    report(i);
  }
  RegressResult r;
  for (auto& v : per_run) r.checks.insert(r.checks.end(), v.begin(), v.end());
  return r;
}

std::string ChecksTable(const RegressResult& r) {
  std::string s =
      "| suite | case | seed | metric | expected | measured | result |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const auto& c : r.checks)
    s += "| " + c.suite + " | " + c.case_name + " | " + std::to_string(c.seed) + " | " + c.metric +
         " | " + Cell(c.expected) + " | " + Cell(c.measured) + " | " +
         (c.pass ? "PASS" : "**FAIL**") + " |\n";
  return s;
}

std::string ReportMarkdown(const RegressResult& r) {
  const int f = r.Failures();
  std::string s = "# lagrsim regress\n\n" + ChecksTable(r) + "\n";
  s += std::to_string(r.checks.size() - f) + " of " + std::to_string(r.checks.size()) +
       " checks passed, " + std::to_string(f) + " failed.\n";
  if (f) {
    s += "\n## Failures\n\n";
    for (const auto& c : r.checks)
      if (!c.pass)
        s += "- " + c.suite + "/" + c.case_name + " seed " + std::to_string(c.seed) + ": " +
             c.metric + ": expected " + c.expected + ", measured " + c.measured + "\n";
  }
  return s;
}

std::string JUnitXml(const RegressResult& r) {
  std::vector<std::string> order;
  for (const auto& c : r.checks)
    if (std::find(order.begin(), order.end(), c.suite) == order.end()) order.push_back(c.suite);
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"lagrsim regress\" tests=\"" +
      std::to_string(r.checks.size()) + "\" failures=\"" + std::to_string(r.Failures()) + "\">\n";
  for (const auto& suite : order) {
    std::string body;
    int n = 0, f = 0;
    for (const auto& c : r.checks) {
      if (c.suite != suite) continue;
      ++n;
      body += "    <testcase classname=\"" + XmlEscape(c.suite + "." + c.case_name) + "\" name=\"" +
              XmlEscape("seed " + std::to_string(c.seed) + ": " + c.metric) + "\"";
      if (c.pass) {
        body += "/>\n";
        continue;
      }
      ++f;
      const std::string msg = "expected " + c.expected + ", measured " + c.measured;
      body += ">\n      <failure message=\"" + XmlEscape(msg) + "\" type=\"expectation\">" +
              XmlEscape(c.metric + ": " + msg) + "</failure>\n    </testcase>\n";
    }
    x += "  <testsuite name=\"" + XmlEscape(suite) + "\" tests=\"" + std::to_string(n) +
         "\" failures=\"" + std::to_string(f) + "\" errors=\"0\">\n" + body + "  </testsuite>\n";
  }
  return x + "</testsuites>\n";
}

void WriteReports(const RegressResult& r, const std::string& dir) {
  fs::create_directories(dir);
  core::WriteFileAtomic(fs::path(dir) / "report.md", ReportMarkdown(r));
  core::WriteFileAtomic(fs::path(dir) / "junit.xml", JUnitXml(r));
}

}  // namespace lagr::regress
