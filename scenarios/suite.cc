#include "scenarios/suite.h"

#include <stdexcept>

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

}  // namespace lagr::scenarios
