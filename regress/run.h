#pragma once
// Runs regression suites (regress/suite.h): every case x seed is simulated (scenario cases, into
// OUT/runs/<suite>/<case>/seed_<seed>/) or read (log cases), measured (regress/metrics.h) and
// checked against its bounds. The rows, the report and the JUnit XML depend only on the suites
// and their seeds, never on the thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "regress/metrics.h"
#include "regress/suite.h"

namespace lagr::regress {

/// One checked bound of one case x seed.
struct Check {
  std::string suite, case_name;
  uint64_t seed = 0;
  std::string metric, expected, measured;
  bool pass = false;
};

struct RegressResult {
  std::vector<Check> checks;  ///< suite, case, seed and bound order
  int Failures() const;
};

/// True when `m` satisfies `e`.
bool Satisfies(const Expectation& e, const Measured& m);

/// Runs every case x seed of `suites` on up to `threads` workers (0: all cores); simulated logs
/// go under `out_dir`/runs/. Scenario files are loaded before anything runs (a bad one throws
/// core::ConfigError). A simulation or a log that fails makes every bound of its run fail with
/// the error as the measured value.
RegressResult RunSuites(const std::vector<RegressionSuite>& suites, const std::string& out_dir,
                        int threads, bool verbose = true);

/// The table printed by `lagrsim regress` (Markdown, failures marked **FAIL**).
std::string ChecksTable(const RegressResult& r);
/// report.md: the table and a summary line.
std::string ReportMarkdown(const RegressResult& r);
/// JUnit XML: a testsuite per suite, a testcase per case x seed x metric, <failure> on failure.
std::string JUnitXml(const RegressResult& r);
/// Writes `dir`/report.md and `dir`/junit.xml atomically.
void WriteReports(const RegressResult& r, const std::string& dir);

}  // namespace lagr::regress
