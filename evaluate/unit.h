#pragma once
// One unit of `lagrsim evaluate`: one variant (default, nuisance-off) at one evaluation seed, run
// by its own process (`lagrsim evaluate-seed`, hidden) into OUT/<variant>/seed<NNN>/:
//   logs/<locale>/       the seed's TrialLogs
//   suite.yaml           the experiment suite over them (the seed's balancing and folds)
//   selection/, proprio/ or experiments/ (and vae/), registration_quality.md
//   result.txt           "metric<TAB>value" per line (atomic), the only input of the tables
//   done.json            the completion marker, written last (atomic): the unit's id, the hash
//                        of its configuration and the hash of result.txt
// A unit counts as done only with the marker of its current configuration and result.txt; any
// other unit is redone from scratch (its folder removed first).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lagr::evaluate {

struct Unit {
  std::string variant;  ///< world.h kDefault or kNuisanceOff
  int seed = 1;
  bool vision = false;  ///< runs the vision experiments (and the VAE when the features are vae)
};

/// "default/seed003".
std::string UnitId(const Unit& u);
std::filesystem::path UnitDir(const std::filesystem::path& out, const Unit& u);

using Metrics = std::vector<std::pair<std::string, std::string>>;

/// result.txt's text and back; values are one line without tabs ("NA": not measured). Throws
/// std::runtime_error naming `file` for a malformed line.
std::string ResultText(const Metrics& m);
Metrics ParseResult(const std::string& text, const std::string& file);

/// Writes result.txt, then done.json (both atomic) into `dir`.
void WriteUnitResult(const std::filesystem::path& dir, const std::string& id,
                     const std::string& config_hash, const Metrics& m);
/// "" when the unit in `dir` is done for `config_hash`, else why not ("no completion marker",
/// "its configuration changed", "completion marker corrupt or not matching result.txt").
std::string UnitNotDone(const std::filesystem::path& dir, const std::string& id,
                        const std::string& config_hash);
/// The metrics of a done unit.
Metrics ReadUnitResult(const std::filesystem::path& dir);

}  // namespace lagr::evaluate
