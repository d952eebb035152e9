#pragma once
// The output folders of the experiments (lagrsim select-sensors, lagrsim experiment proprio):
// tables (Markdown, CSV), confusion matrices (PNG), the winner and the model, written into a
// folder the caller renames into place when complete (core::AtomicDir).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "perception/proprio_experiment.h"

namespace lagr::report {

/// Confusion matrix and metrics of one run: <stem>_confusion.csv, <stem>_metrics.csv, <stem>.md
/// and <stem>_confusion.png in `dir`.
void WriteRun(const std::filesystem::path& dir, const std::string& stem, const std::string& title,
              const perception::RunResult& r);

/// The sensor selection of `suite` trained on `train` and validated on `validation`:
/// selection.csv, selection.md, winner.* and baseline.* (WriteRun), winner.yaml (read by
/// ReadWinner) and the winner's model winner_model.yaml (LoadWinnerModel).
void WriteSelection(const std::filesystem::path& dir, const perception::SelectionResult& r,
                    const perception::ExperimentSuite& suite,
                    const std::vector<const perception::LocaleData*>& train,
                    const perception::LocaleData& validation);

/// The sensors and window of a selection folder's winner.yaml; throws std::runtime_error naming
/// the file.
perception::RunSpec ReadWinner(const std::string& selection_dir);

/// The winner's model saved by WriteSelection (winner_model.yaml); throws std::runtime_error
/// when it is missing, perception::ClassifierFileError naming the file when it is bad.
std::shared_ptr<const perception::DagClassifier> LoadWinnerModel(const std::string& selection_dir);

/// The proprio experiment with `spec`: proprio.*, proprio_by_move.* and proprio_unfiltered.*
/// (WriteRun), model.yaml,
/// path_predictions.csv and report.md. Returns report.md's text.
std::string WriteProprio(const std::filesystem::path& dir, const perception::ProprioResult& r,
                         const perception::RunSpec& spec, const perception::ExperimentSuite& suite,
                         const std::vector<const perception::LocaleData*>& train,
                         const perception::LocaleData& test);

/// "a, b, c": the locales' names.
std::string LocaleNames(const std::vector<const perception::LocaleData*>& v);

}  // namespace lagr::report
