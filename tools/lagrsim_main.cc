// lagrsim: the command line of the testbed.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace {

using lagr::scenarios::ConfigError;

int Validate(const std::vector<std::string>& files) {
  int bad = 0;
  for (const auto& f : files) {
    try {
      lagr::scenarios::LoadScenario(f);
      std::cout << f << ": ok\n";
    } catch (const ConfigError& e) {
      std::cerr << e.what() << "\n";
      ++bad;
    }
  }
  return bad ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lagrsim: simulation testbed for self-supervised terrain perception"};
  app.require_subcommand(1);

  std::vector<std::string> validate_files;
  auto* validate = app.add_subcommand("validate", "check scenario files; exit 0 only if all are valid");
  validate->add_option("files", validate_files, "scenario YAML files")->required();

  auto* schema = app.add_subcommand("schema", "print the reference of every scenario key (Markdown)");

  CLI11_PARSE(app, argc, argv);
  if (*validate) return Validate(validate_files);
  if (*schema) {
    std::cout << lagr::scenarios::ScenarioReferenceMarkdown();
    return 0;
  }
  return 2;
}
