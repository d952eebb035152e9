#include "core/profile.h"

#include <cstdio>

namespace lagr::core {

void StageProfile::Add(const std::string& stage, double seconds, const std::string& within) {
  std::lock_guard<std::mutex> lock(mu_);
  for (auto& s : stages_)
    if (s.name == stage) {
      s.seconds += seconds;
      ++s.calls;
      return;
    }
  stages_.push_back({stage, seconds, 1, within});
}

std::vector<StageProfile::Stage> StageProfile::Stages() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stages_;
}

double StageProfile::TopLevelSeconds() const {
  double t = 0;
  for (const auto& s : Stages())
    if (s.within.empty()) t += s.seconds;
  return t;
}

namespace {

std::string Row(const std::string& name, double s, double share, double reference_s,
                bool empty_reference = false) {
  char buf[256];
  if (empty_reference)
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.1f %% | |\n", name.c_str(), s, 100 * share);
  else if (reference_s > 0)
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.1f %% | %.1f |\n", name.c_str(), s, 100 * share,
                  s > 0 ? reference_s / s : 0.0);
  else
    std::snprintf(buf, sizeof buf, "| %s | %.3f | %.1f %% |\n", name.c_str(), s, 100 * share);
  return buf;
}

}  // namespace

std::string StageProfile::Table(double total_s, double reference_s,
                                const std::string& reference_name) const {
  const auto stages = Stages();
  std::string out = reference_s > 0
                        ? "| stage | s | share | " + reference_name + " |\n|---|---|---|---|\n"
                        : std::string("| stage | s | share |\n|---|---|---|\n");
  double top = 0;
  for (const auto& s : stages) {
    if (!s.within.empty()) continue;
    top += s.seconds;
    out += Row(s.name, s.seconds, total_s > 0 ? s.seconds / total_s : 0, reference_s);
    for (const auto& c : stages)
      if (c.within == s.name)
        out += Row("of which " + c.name, c.seconds, s.seconds > 0 ? c.seconds / s.seconds : 0, 0,
                   reference_s > 0);
  }
  if (total_s > top * 1.0005)
    out += Row("other", total_s - top, (total_s - top) / total_s, reference_s);
  out += Row("**whole**", total_s, 1, reference_s);
  return out;
}

}  // namespace lagr::core
