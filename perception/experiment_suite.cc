#include "perception/experiment_suite.h"

#include <filesystem>

namespace lagr::perception {

std::string ResolveRelative(const std::string& base, const std::string& p) {
  if (p.empty()) return p;
  const std::filesystem::path q(p);
  if (q.is_absolute()) return p;
  return (std::filesystem::path(base) / q).lexically_normal().string();
}

bool PathExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

ExperimentSuite LoadExperimentSuite(const std::string& path) {
  ExperimentSuite s;
  s.base_dir = std::filesystem::path(path).parent_path().string();
  if (s.base_dir.empty()) s.base_dir = ".";
  core::LoadConfigFile(path, s);
  for (auto& l : s.locales) {
    l.scenario = ResolveRelative(s.base_dir, l.scenario);
    l.log = ResolveRelative(s.base_dir, l.log);
  }
  s.cache_dir = ResolveRelative(s.base_dir, s.cache_dir);
  if (!s.vision.vae_model.empty())
    s.vision.vae_model = ResolveRelative(s.base_dir, s.vision.vae_model);
  return s;
}

std::string ExperimentSuiteReferenceMarkdown() {
  ExperimentSuite s;
  core::SchemaWriter w;
  return w.Document(s);
}

}  // namespace lagr::perception
