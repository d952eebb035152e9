#pragma once
// `lagrsim import borealtc DIR --out LOGS`: real robot datasets into TrialLogs (importers/).
#include <string>

namespace lagr::tools {

struct ImportArgs {
  std::string in_dir;
  std::string out_dir;
  bool force = false;  ///< replace an existing out_dir
  int threads = 0;     ///< 0: all cores
};

/// Imports a BorealTC copy (importers/borealtc.h), shows progress, prints a summary and the wall
/// time. Returns the exit code; errors are thrown for the caller's error boundary.
int ImportBorealTc(const ImportArgs& a);

}  // namespace lagr::tools
