#pragma once
// `lagrsim regress SUITE... --out DIR [--threads N]`: loads every regression suite
// (regress/suite.h; any spec error is reported and nothing runs), runs every case x seed,
// prints the table of expected vs measured with failures marked, writes DIR/report.md and
// DIR/junit.xml, and returns 1 when any bound fails.
#include <string>
#include <vector>

namespace lagr::tools {

struct RegressArgs {
  std::vector<std::string> suites;
  std::string out_dir;
  int threads = 0;  ///< 0: all cores
};

int Regress(const RegressArgs& a);

}  // namespace lagr::tools
