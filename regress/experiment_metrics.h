#pragma once
// Experiment results a regression suite can bound (regress/suite.h, cases with `experiment:`),
// measured by running what they need of an experiment suite (perception/experiment_suite.h):
//   selection.min_of_min        the sensor selection's winner on the validation locale (Table 5.9)
//   selection.winner            its sensors and window, "imu-yAccel, contact-bumper-forward 0.40 s"
//   proprio.min_of_min          the proprio experiment on the test locale, mode-filtered per
//   proprio.mean_recall         labelled sequence (thesis Table 7.14's proprio column); with the
//   proprio.recall.<class>      selection's own winner model when a selection.* metric is asked
//                               too, else trained with the suite's proprio.sensors
//   proprio.by_move.min_of_min  the same, mode-filtered per moving interval (what
//                               self-supervision uses)
//   registration.quality_min    registration quality (regress/registration_quality.h: inside
//   registration.quality.<locale>  points whose footprint label is their true class) of every
//                               suite locale with lidar and cameras (min), or of one
// A metric that cannot be measured (no validation locale, a class the test locale does not
// label, a locale without cameras) is !ok with the reason.
#include <map>
#include <string>
#include <vector>

#include "regress/metrics.h"

namespace lagr::regress {

/// Whether `metric` is one of the experiment metrics above (the locale of
/// registration.quality.<locale> is not checked here), and whether it is text.
bool IsExperimentMetric(const std::string& metric);
bool TextExperimentMetric(const std::string& metric);
/// The names and patterns, for messages.
std::string ExperimentMetricNamesHelp();

/// Runs what `metrics` need of the experiment suite in `suite_file` (scenario locales simulated
/// through pipeline's locale cache in `cache_dir`) on `threads` workers and measures them.
/// Throws what loading the suite or its logs throws.
std::map<std::string, Measured> MeasureExperiment(const std::string& suite_file,
                                                  const std::vector<std::string>& metrics,
                                                  const std::string& cache_dir, int threads);

}  // namespace lagr::regress
