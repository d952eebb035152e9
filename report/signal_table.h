#pragma once
// Per-class, per-locale statistics of a signal over the labelled 200 ms windows of TrialLogs:
// how far apart the classes are and how much the locales differ (docs/proprio_model.md).
#include <string>
#include <vector>

namespace lagr::report {

/// Markdown table: class, locale, windows, mean and std of log10 rms (in the sensor's unit)
/// and of the spectral centroid (Hz), followed by the separation d' = |mean difference| /
/// pooled std of log-rms for every pair of classes present. Throws on a bad log.
std::string SignalTable(const std::vector<std::string>& log_dirs, const std::string& signal,
                        double window_s = 0.2);

}  // namespace lagr::report
