#include "report/vision_report.h"

#include <sstream>

#include "core/atomic_file.h"
#include "core/format.h"
#include "report/experiment_report.h"

namespace lagr::report {

namespace fs = std::filesystem;

std::string WriteComparison(const fs::path& dir, const perception::ExperimentSuite& suite,
                            const perception::RunSpec& spec, const perception::ProprioResult& pr,
                            const perception::VisionRun& floor,
                            const perception::VisionRun& selfsup,
                            const perception::VisionRun& ceiling,
                            const std::vector<const perception::LocaleData*>& train,
                            const perception::LocaleData& test) {
  const auto& classes = ceiling.classes;
  struct Table {
    const char* which;
    const char* stem;
    const char* title;
  };
  const Table tables[] = {
      {"recall", "recall", "Recall (thesis Table 7.14)"},
      {"precision", "normalised_precision", "Normalised precision (thesis Table 7.15)"},
      {"precision-without-treeBig", "normalised_precision_without_treeBig",
       "Normalised precision, treeBig ignored for self-sup and ceiling (thesis Table 7.16)"}};
  std::ostringstream md;
  md << "# The four experiments (" << suite.name << ")\n\n"
     << "Train locales " << LocaleNames(train) << "; test locale " << test.name << ". Proprio: ("
     << spec.SensorLabel() << ", " << core::Fixed(spec.window_s, 2) << " s), mode filter "
     << suite.proprio.mode_filter << ". Vision: " << suite.vision.features << " features of "
     << suite.vision.patch_px << " px patches (" << suite.vision.camera << " camera), at most "
     << suite.vision.max_train_per_class
     << " training patches per class before balancing to the smallest class; floor tested "
     << (suite.vision.floor_test == "whole" ? "on the whole image" : "outside the path")
     << ", ceiling and self-supervision outside the path, against the painted labels.\n\n"
     << "Averages over the classes inside the path (";
  for (size_t i = 0; i < classes.size(); ++i)
    md << (i ? ", " : "") << triallog::ClassName(classes[i]);
  md << "), means of the rounded per-class values as the thesis prints them.\n\n";
  fs::create_directories(dir / "tables");
  for (const auto& t : tables) {
    const auto ct =
        perception::MakeComparisonTable(t.which, pr.filtered, floor, selfsup, ceiling, classes);
    core::WriteFileAtomic(dir / "tables" / (std::string(t.stem) + ".md"),
                          "# " + std::string(t.title) + "\n\n" + ct.Markdown());
    core::WriteFileAtomic(dir / "tables" / (std::string(t.stem) + ".csv"), ct.Csv());
    md << "## " << t.title << "\n\n" << ct.Markdown() << "\n";
  }
  const std::string dp = perception::VisionDataPointsMarkdown({&floor, &ceiling, &selfsup});
  core::WriteFileAtomic(dir / "tables" / "data_points.md",
                        "# Vision data points (thesis Tables 7.6, 7.9, 7.12)\n\n" + dp);
  md << "## Vision data points (Tables 7.6, 7.9, 7.12)\n\n" << dp << "\n";
  md << "Model classes: floor";
  for (auto c : floor.classes) md << " " << triallog::ClassName(c);
  md << "; ceiling";
  for (auto c : ceiling.classes) md << " " << triallog::ClassName(c);
  md << "; self-supervision";
  for (auto c : selfsup.classes) md << " " << triallog::ClassName(c);
  md << ".\n";
  for (const auto* r : {&floor, &ceiling, &selfsup})
    for (const auto& w : r->warnings) md << "\nWarning: " << w << ".\n";
  core::WriteFileAtomic(dir / "report.md", md.str());
  return md.str();
}

}  // namespace lagr::report
