#include "pipeline/batch.h"

#include <cstdio>
#include <filesystem>
#include <mutex>

#include "core/atomic_file.h"
#include "core/parallel.h"
#include "pipeline/simulate.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"

namespace lagr::pipeline {

bool BatchResult::ok() const {
  if (!load_errors.empty()) return false;
  for (const auto& e : errors)
    if (!e.empty()) return false;
  return true;
}

BatchResult RunBatch(const std::vector<std::string>& files, const std::string& out, int threads,
                     bool force) {
  BatchResult r;
  std::vector<scenarios::Scenario> scs;
  std::vector<scenarios::SuiteSpec> suites;
  for (const auto& f : files) {
    try {
      suites.emplace_back();
      scs.push_back(scenarios::LoadScenario(f, &suites.back()));
    } catch (const scenarios::ConfigError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      r.load_errors.push_back(e.what());
    }
  }
  if (!r.load_errors.empty()) return r;
  std::vector<std::string> rows(scs.size());
  r.errors.assign(scs.size(), "");
  std::mutex io;
  // Each task catches its own failure: one broken scenario must not cancel the others.
  core::ParallelFor(static_cast<int64_t>(scs.size()), threads, [&](int64_t task, int) {
    const size_t i = static_cast<size_t>(task);
    const auto& sc = scs[i];
    try {
      const auto s =
          SimulateToLog(sc, sc.suite.empty() ? nullptr : &suites[i],
                        (std::filesystem::path(out) / sc.name).string(), force, nullptr, 1);
      rows[i] = s.summary.Row(sc.name);
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "[%zu/%zu] %s: %.1f s simulated in %.2f s (%s)\n", i + 1, scs.size(),
                   sc.name.c_str(), s.summary.duration_s, s.wall_s, s.summary.end_reason.c_str());
    } catch (const std::exception& e) {
      r.errors[i] = files[i] + ": error: " + e.what();
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "%s\n", r.errors[i].c_str());
    }
  });
  r.table = sim::TrialSummary::Header();
  for (const auto& row : rows) r.table += row;
  if (!r.ok()) return r;
  const auto path = std::filesystem::path(out) / "summary.md";
  core::WriteFileAtomic(path, "# lagrsim: simulated thesis locales\n\n" + r.table);
  r.summary = path.string();
  return r;
}

}  // namespace lagr::pipeline
