// regress/registration_quality.h MeasureRegistration against the scene's class map: the labelled
// inside points of a simulated veg2-1 trial compared with the class the scene has at their
// (x, y), beside the class of the part the ray hit. Every registered point lies in the scene;
// the ground (grass) footprints agree with the class map everywhere; the disagreements are
// vegetation footprints over the ground strip; labels moved to another class agree with neither
// truth. (Measured: hit part 0.9033, class map 0.8695: docs/registration.md.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "perception/vision_experiment.h"
#include "pipeline/simulate.h"
#include "regress/registration_quality.h"
#include "scenarios/scenario.h"

namespace fs = std::filesystem;

namespace {

TEST(RegistrationClassMap, AgreesWherePointsLieAndNotWithWrongLabels) {
  const fs::path dir =
      fs::temp_directory_path() / ("lagr_registration_class_map_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto sc = lagr::scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) +
                                          "/scenarios/locales/veg2-1.yaml");
  lagr::pipeline::SimulateToLog(sc, nullptr, (dir / "log").string(), true, nullptr, 2);
  const auto l = lagr::perception::LoadVisionLocale(
      "veg2-1", "", (dir / "log").string(), lagr::perception::VisionSpec{}, 0.2, 0.5, nullptr, 2);
  const auto q = lagr::regress::MeasureRegistration(l);
  std::printf("%s", lagr::regress::RegistrationQualityMarkdown({q}).c_str());
  std::printf("veg2-1: %lld labelled, hit part %.4f, class map %.4f (%lld in the scene)\n",
              static_cast<long long>(q.labelled), q.Fraction(), q.MapFraction(),
              static_cast<long long>(q.mapped));
  ASSERT_GT(q.labelled, 100);
  EXPECT_EQ(q.mapped, q.labelled);  // every registered point lies in the scene
  const int grass = static_cast<int>(lagr::triallog::TerrainClass::kGrass);
  const int bramble = static_cast<int>(lagr::triallog::TerrainClass::kBramble);
  int64_t grass_points = 0;
  for (int b = 0; b < lagr::triallog::kNumClasses; ++b) {
    grass_points += q.confusion_map[grass][b];
    if (b != grass) {
      EXPECT_EQ(q.confusion_map[grass][b], 0) << "grass footprint on class " << b;
    }
    if (b != grass && b != bramble) {
      EXPECT_EQ(q.confusion_map[bramble][b], 0) << "bramble footprint on class " << b;
    }
  }
  EXPECT_GT(grass_points, 100);
  EXPECT_EQ(q.agree_map + q.confusion_map[bramble][grass], q.mapped);
  // The same points with every label moved to the next class agree with neither truth.
  auto wrong = l;
  for (auto& s : wrong.stops)
    for (auto& p : s.points)
      if (!p.labels.empty() && p.labels[0] >= 0)
        p.labels[0] = static_cast<int8_t>((p.labels[0] + 1) % lagr::triallog::kNumClasses);
  const auto w = lagr::regress::MeasureRegistration(wrong);
  EXPECT_EQ(w.labelled, q.labelled);
  EXPECT_LT(w.MapFraction(), 0.1);
  EXPECT_LT(w.Fraction(), 0.1);
  fs::remove_all(dir);
}

}  // namespace
