#include "tools/import_commands.h"

#include <chrono>
#include <cstdio>
#include <map>

#include "core/parallel.h"
#include "core/progress.h"
#include "importers/borealtc.h"

namespace lagr::tools {

int ImportBorealTc(const ImportArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  core::Progress prog("import borealtc", "runs");
  const auto r = importers::ImportBorealTc(a.in_dir, a.out_dir, {a.threads, a.force},
                                           [&](int d, int t) { prog.Update(d, t); });
  prog.Done();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::map<std::string, std::pair<int, double>> per_class;  // runs, labelled seconds
  int unsettled = 0;
  for (const auto& x : r.runs) {
    per_class[x.cls].first += 1;
    per_class[x.cls].second += x.cut.t_cv_end - x.cut.t_cv_start;
    unsettled += x.cut.settled ? 0 : 1;
  }
  for (const auto& [cls, v] : per_class)
    std::printf("%-12s %3d runs, %7.1f s labelled\n", cls.c_str(), v.first, v.second);
  if (unsettled)
    std::printf("%d runs never settle at a cruise speed: labelled over their whole motion\n",
                unsettled);
  std::printf("imported %zu runs into %s in %.2f s (%d threads)\n", r.runs.size(),
              a.out_dir.c_str(), s, core::ResolveThreads(a.threads));
  return 0;
}

}  // namespace lagr::tools
