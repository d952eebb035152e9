#include "scenarios/suite.h"

#include <stdexcept>

#include "core/rng.h"

namespace lagr::scenarios {

const BoardSpec& SuiteSpec::Board(const std::string& n) const {
  for (const auto& b : boards)
    if (b.name == n) return b;
  throw std::out_of_range("no board " + n);
}

const SensorTypeSpec& SuiteSpec::Type(const std::string& n) const {
  for (const auto& t : types)
    if (t.name == n) return t;
  throw std::out_of_range("no sensor type " + n);
}

SuiteSpec LoadSuite(const std::string& path, const std::vector<std::string>& mount_names) {
  SuiteSpec s;
  s.mount_names = mount_names;
  s.check_mounts = true;
  LoadConfigFile(path, s);
  return s;
}

SuiteSpec DrawBoardClocks(SuiteSpec suite, uint64_t seed) {
  for (auto& b : suite.boards) {
    core::Rng rng(seed, "clock." + b.name);
    const double offset = rng.Uniform(suite.clock_offset_range_s[0], suite.clock_offset_range_s[1]);
    const double drift =
        rng.Uniform(suite.clock_drift_range_ppm[0], suite.clock_drift_range_ppm[1]);
    if (!b.offset_given) b.clock_offset_s = offset;
    if (!b.drift_given) b.clock_drift_ppm = drift;
  }
  return suite;
}

}  // namespace lagr::scenarios
