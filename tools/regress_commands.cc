#include "tools/regress_commands.h"

#include <cstdio>

#include "core/config_io.h"
#include "regress/run.h"

namespace lagr::tools {

int Regress(const RegressArgs& a) {
  std::vector<regress::RegressionSuite> suites;
  bool bad = false;
  for (const auto& f : a.suites) {
    try {
      suites.push_back(regress::LoadRegressionSuite(f));
    } catch (const core::ConfigError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      bad = true;
    }
  }
  for (size_t i = 0; i < suites.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (suites[i].name == suites[j].name) {
        std::fprintf(stderr, "%s: error: name: suite name '%s' is also the name of %s\n",
                     suites[i].file.c_str(), suites[i].name.c_str(), suites[j].file.c_str());
        bad = true;
      }
  if (bad) return 1;
  const regress::RegressResult r = regress::RunSuites(suites, a.out_dir, a.threads);
  std::printf("%s", regress::ChecksTable(r).c_str());
  regress::WriteReports(r, a.out_dir);
  const int f = r.Failures();
  std::printf("\n%zu of %zu checks passed, %d failed; wrote %s/report.md and %s/junit.xml\n",
              r.checks.size() - f, r.checks.size(), f, a.out_dir.c_str(), a.out_dir.c_str());
  return f ? 1 : 0;
}

}  // namespace lagr::tools
