#pragma once
// Several scenarios simulated in parallel (core::ParallelFor), each into OUT/<name>/, with a
// summary table of the trials written to OUT/summary.md when every one succeeded.
#include <string>
#include <vector>

namespace lagr::pipeline {

struct BatchResult {
  std::vector<std::string> load_errors;  ///< scenario files that failed to load: none simulated
  std::vector<std::string> errors;       ///< per scenario: "" or "file: error: ..."
  std::string table;                     ///< sim::TrialSummary rows of the scenarios, in order
  std::string summary;                   ///< the summary file written ("" after an error)
  bool ok() const;
};

/// Loads every file, then simulates them on `threads` workers (0 = all cores; one synthesis
/// thread each) into `out`/<scenario name>/ (replacing existing logs when `force`). Progress and
/// each failure go to stderr as they happen; a failed scenario does not stop the others. The
/// result does not depend on the thread count. Throws core::IoError when the summary cannot be
/// written.
BatchResult RunBatch(const std::vector<std::string>& files, const std::string& out, int threads,
                     bool force);

}  // namespace lagr::pipeline
