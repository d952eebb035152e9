#pragma once
// The output of `lagrsim experiment all` beside the experiments' own folders: the thesis's
// comparison tables 7.14 (recall), 7.15 (normalised precision) and 7.16 (normalised precision
// without treeBig) as Markdown and CSV in tables/, the data-point counts (Tables 7.6, 7.9, 7.12)
// and report.md.
#include <filesystem>
#include <string>
#include <vector>

#include "perception/proprio_experiment.h"
#include "perception/vision_experiment.h"

namespace lagr::report {

/// Writes tables/{recall,normalised_precision,normalised_precision_without_treeBig}.{md,csv},
/// tables/data_points.md and report.md into `dir`; returns report.md's text. The tables' classes
/// are those truly inside the path of the test locale (the ceiling's model classes).
std::string WriteComparison(const std::filesystem::path& dir,
                            const perception::ExperimentSuite& suite,
                            const perception::RunSpec& spec, const perception::ProprioResult& pr,
                            const perception::VisionRun& floor,
                            const perception::VisionRun& selfsup,
                            const perception::VisionRun& ceiling,
                            const std::vector<const perception::LocaleData*>& train,
                            const perception::LocaleData& test);

}  // namespace lagr::report
