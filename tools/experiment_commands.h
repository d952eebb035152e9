#pragma once
// `lagrsim select-sensors SUITE --out DIR` and `lagrsim experiment proprio SUITE --out DIR`:
// resolve the suite's locales to TrialLogs (simulating and caching scenario locales,
// pipeline/locale_cache.h), run the perception core's experiments (perception/proprio_experiment.h)
// and have report/experiment_report.h write tables (Markdown, CSV), confusion matrices (PNG) and
// the model into DIR, atomically (core::AtomicDir: a sibling folder renamed into place).
#include <string>
#include <vector>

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
/// `lagrsim experiment all SUITE --out DIR`: the proprio experiment (proprio/), the vision floor,
/// ceiling and self-supervision (floor/, ceiling/, selfsup/: confusion matrices, metrics,
/// prediction overlays), registration figures of the test locale (registration/) and the
/// comparison tables 7.14-7.16 (tables/) with report.md.
int ExperimentAll(const ExperimentArgs& a);
/// `lagrsim experiment floor|ceiling|selfsup SUITE --out DIR`: one vision experiment
/// (`which`): DIR/<which>/ (confusion matrix, metrics, overlays), registration/ and
/// data_points.md. The self-supervision runs the proprio experiment first (its predictions).
int ExperimentVision(const ExperimentArgs& a, const std::string& which);

/// `lagrsim register LOG --stop N --out PNG` and `lagrsim registration-quality LOG...`.
struct RegistrationArgs {
  std::vector<std::string> logs;
  std::string suite_file;  ///< optional: its vision/proprio/pipeline settings
  int stop = 0;            ///< register: the stop drawn (index among the log's extero stops)
  std::string out;         ///< register: PNG; registration-quality: folder of figures ("": none)
  int threads = 0;
};
/// Registers a log with its human labels, prints each stop's counts and draws one stop (thesis
/// Figs. 4.8-4.10).
int Register(const RegistrationArgs& a);
/// The fraction of inside points whose footprint label is their true class (truth/), per log,
/// as a Markdown table; with `out`, registration_<locale>.png per log.
int RegistrationQualityCommand(const RegistrationArgs& a);
/// `lagrsim terrain-map-quality MAP_YAML LOG`: the map's cells against the log's truth (reads
/// truth/), as Markdown. `out` holds MAP_YAML.
int TerrainMapQualityCommand(const RegistrationArgs& a);

}  // namespace lagr::tools
