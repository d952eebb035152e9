#pragma once
// `lagrsim select-sensors SUITE --out DIR` and `lagrsim experiment proprio SUITE --out DIR`:
// resolve the suite's locales to TrialLogs (simulating and caching scenario locales,
// pipeline/locale_cache.h), run the perception core's experiments (perception/proprio_experiment.h)
// and have report/experiment_report.h write tables (Markdown, CSV), confusion matrices (PNG) and
// the model into DIR, atomically (core::AtomicDir: a sibling folder renamed into place).
#include <string>

namespace lagr::tools {

struct ExperimentArgs {
  std::string suite_file;
  std::string out_dir;
  std::string cache_dir;      ///< empty: the suite's cache_dir, else <out>/../cache
  std::string selection_dir;  ///< experiment proprio: take the sensors from this selection
  bool force = false;         ///< replace an existing out_dir
  int threads = 0;            ///< 0: all cores
};

/// Return the process exit code; errors are thrown for the caller's error boundary to report
/// (tools/lagrsim_main.cc).
int SelectSensors(const ExperimentArgs& a);
int ExperimentProprio(const ExperimentArgs& a);

}  // namespace lagr::tools
