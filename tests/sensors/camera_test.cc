// The camera pair (sensors/camera.h): the calibration and its reader (triallog/calibration.h)
// agree with the renderer's projection; a hand-made scene (a plane, a pavement patch, one trunk)
// renders the expected mask pixels at projected positions; lidar-like points cast against a
// thesis locale's mesh land on pixels of their own class; masks hold only documented colours;
// images are byte-identical across runs, fresh contexts and LP_NUM_THREADS; appearance differs
// more between locales than between stops of one locale; OpenGL failures throw.
#include "sensors/camera.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include "core/rng.h"
#include "scenes/mesh.h"
#include "sensors/embree_caster.h"
#include "triallog/calibration.h"
#include "triallog/writer.h"

namespace lagr::sensors {
namespace {

namespace fs = std::filesystem;
using scenarios::TerrainClass;
constexpr double kPi = 3.14159265358979323846;

const char* kLocales[] = {"sea2-11", "wood1-7", "wood1-8",   "bush4-1",
                          "tree2-1", "veg2-1",  "bramble1-1"};

std::string LocaleFile(const std::string& id) {
  return std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id + ".yaml";
}

// A point of W in the vehicle frame of `p`: X_V = R_WV^T (X_W - p).
Vec3 VehicleFromWorld(const VehiclePose& p, const Vec3& w) {
  const double cy = std::cos(p.yaw), sy = std::sin(p.yaw), cp = std::cos(p.pitch),
               sp = std::sin(p.pitch);
  const double cr = std::cos(p.roll), sr = std::sin(p.roll);
  // R_WV = Rz Ry Rx, row-major.
  const double R[9] = {cy * cp,
                       cy * sp * sr - sy * cr,
                       cy * sp * cr + sy * sr,
                       sy * cp,
                       sy * sp * sr + cy * cr,
                       sy * sp * cr - cy * sr,
                       -sp,
                       cp * sr,
                       cp * cr};
  const double d[3] = {w[0] - p.x, w[1] - p.y, w[2] - p.z};
  return {R[0] * d[0] + R[3] * d[1] + R[6] * d[2], R[1] * d[0] + R[4] * d[1] + R[7] * d[2],
          R[2] * d[0] + R[5] * d[1] + R[8] * d[2]};
}
Vec3 WorldFromVehicle(const VehiclePose& p, const Vec3& v) {
  const double cy = std::cos(p.yaw), sy = std::sin(p.yaw), cp = std::cos(p.pitch),
               sp = std::sin(p.pitch);
  const double cr = std::cos(p.roll), sr = std::sin(p.roll);
  const double R[9] = {cy * cp,
                       cy * sp * sr - sy * cr,
                       cy * sp * cr + sy * sr,
                       sy * cp,
                       sy * sp * sr + cy * cr,
                       sy * sp * cr - cy * sr,
                       -sp,
                       cp * sr,
                       cp * cr};
  return {p.x + R[0] * v[0] + R[1] * v[1] + R[2] * v[2],
          p.y + R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
          p.z + R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

// The class at the pixel nearest to a projected point, or -1 outside the image.
int ClassAt(const CameraFrame& f, double u, double v) {
  const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
  if (iu < 0 || iv < 0 || iu >= f.class_index.cols || iv >= f.class_index.rows) return -1;
  return f.class_index.at<uint8_t>(iv, iu);
}

// Pixels within `r` px (Chebyshev) of a pixel of another class.
cv::Mat NearBoundary(const cv::Mat& cls, int r) {
  cv::Mat hi, lo;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1));
  cv::dilate(cls, hi, k);
  cv::erode(cls, lo, k);
  return hi != lo;
}

uint64_t Fnv(const cv::Mat& a, uint64_t h = 1469598103934665603ULL) {
  for (int r = 0; r < a.rows; ++r) {
    const uint8_t* p = a.ptr<uint8_t>(r);
    for (size_t i = 0; i < a.cols * a.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ULL;
  }
  return h;
}

struct Locale {
  scenarios::Scenario sc;
  scenes::Scene scene;
  scenes::Mesh mesh;
};
Locale LoadLocale(const std::string& id) {
  Locale l;
  l.sc = scenarios::LoadScenario(LocaleFile(id));
  l.scene = scenes::BuildScene(l.sc);
  l.mesh = scenes::TriangulateScene(l.scene);
  return l;
}

// The vehicle level on the ground at each waypoint.
std::vector<VehiclePose> Stops(const scenes::Scene& scene) {
  std::vector<VehiclePose> v;
  for (double x : scene.path.waypoints_x) {
    VehiclePose p;
    p.x = x;
    p.z = scene.ground.Height(x, 0);
    v.push_back(p);
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// Calibration.

TEST(CameraCalibration, PairIsCrossEyedWithAFewColumnsOfOverlap) {
  const scenarios::Scenario sc;
  const auto cal = MakeCalibration(sc);
  ASSERT_EQ(cal.size(), 2u);
  EXPECT_EQ(cal[0].name, "left");
  EXPECT_EQ(cal[0].width, 720);
  EXPECT_EQ(cal[0].height, 487);
  // Azimuth in V (+ = left) of the ray through column u of the middle row, far away.
  auto azimuth = [](const CameraCalibration& c, double u) {
    double x, y;
    EXPECT_TRUE(c.Undistort((u - c.cx) / c.fx, (c.cy - c.cy) / c.fy, &x, &y));
    // Direction in C -> V: d_V = R_CV^T d_C.
    const double dc[3] = {x, y, 1};
    double dv[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) dv[i] += c.R_CV[3 * j + i] * dc[j];
    return std::atan2(dv[1], dv[0]) * 180 / kPi;
  };
  const auto& L = cal[0];
  const auto& R = cal[1];
  // The left camera (y > 0) looks right: its optical axis points to negative y.
  EXPECT_GT(L.PositionInVehicle()[1], 0);
  EXPECT_LT(azimuth(L, L.cx), -5);
  EXPECT_GT(azimuth(R, R.cx), 5);
  const double left_of_left = azimuth(L, 0), right_of_right = azimuth(R, R.width - 1);
  const double total = azimuth(R, 0) - azimuth(L, L.width - 1);
  const double overlap_deg = left_of_left - right_of_right;
  const double overlap_cols = overlap_deg / (sc.cameras.left.hfov_deg / 720);
  std::printf("pair: %.1f deg together, overlap %.2f deg = %.1f columns\n", total, overlap_deg,
              overlap_cols);
  EXPECT_NEAR(total, 72, 3);
  EXPECT_GT(overlap_cols, 1);
  EXPECT_LT(overlap_cols, 20);
}

TEST(CameraCalibration, UndistortInvertsDistort) {
  const auto cal = MakeCalibration(scenarios::Scenario{});
  for (const auto& c : cal)
    for (double yd = -0.25; yd <= 0.25; yd += 0.05)
      for (double xd = -0.36; xd <= 0.36; xd += 0.04) {
        double x, y;
        ASSERT_TRUE(c.Undistort(xd, yd, &x, &y));
        const auto d = c.Distort(x, y);
        EXPECT_NEAR(d[0], xd, 1e-12);
        EXPECT_NEAR(d[1], yd, 1e-12);
      }
}

TEST(CameraCalibration, ReaderAndOpenCvReproduceTheRenderersProjection) {
  scenarios::Scenario sc;
  sc.cameras.left.roll_deg = 1.5;  // exercise every rotation
  const auto cal = MakeCalibration(sc);
  const std::string yaml =
      "format: lagrsim-triallog\nversion: 1\n" + triallog::CalibrationYaml(cal) + "stops: []\n";
  const fs::path dir = fs::temp_directory_path() / ("lagr_calib_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  { std::ofstream(dir / "trial.yaml") << yaml; }
  const auto read = triallog::ReadCalibrationFile((dir / "trial.yaml").string());
  fs::remove_all(dir);
  ASSERT_EQ(read.size(), 2u);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> ux(1.0, 40.0), uy(-20.0, 20.0), uz(-1.0, 4.0);
  double worst = 0;
  int n = 0;
  for (int c = 0; c < 2; ++c) {
    const auto& k = triallog::FindCamera(read, cal[c].name);
    EXPECT_EQ(cv::Size(k.width, k.height), cv::Size(720, 487));
    EXPECT_EQ(k.mount, cal[c].mount);
    std::vector<cv::Point3d> pts;
    std::vector<std::array<double, 2>> want;
    while (pts.size() < 2000) {
      const Vec3 X = {ux(gen), uy(gen), uz(gen)};
      double u, v;
      if (!cal[c].Project(X, &u, &v) || u < -50 || v < -50 || u > 770 || v > 537) continue;
      pts.push_back({X[0], X[1], X[2]});
      want.push_back({u, v});
    }
    std::vector<uint8_t> front;
    const auto px = triallog::ProjectPoints(k, pts, &front);
    for (size_t i = 0; i < pts.size(); ++i, ++n) {
      EXPECT_EQ(front[i], 1);
      worst = std::max({worst, std::abs(px[i].x - want[i][0]), std::abs(px[i].y - want[i][1])});
    }
  }
  std::printf("reader + cv::projectPoints vs renderer: %d points, largest difference %.2e px\n", n,
              worst);
  EXPECT_LT(worst, 0.05);
}

TEST(CameraCalibration, ReaderRejectsBrokenEntries) {
  const auto cal = MakeCalibration(scenarios::Scenario{});
  std::string y = triallog::CalibrationYaml(cal);
  auto read = [](const std::string& text) {
    try {
      triallog::ReadCalibration(YAML::Load(text)["calibration"]);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(read(y), "");
  std::string noK = y;
  const size_t k0 = noK.find("      K: ");
  noK.erase(k0, noK.find('\n', k0) + 1 - k0);
  EXPECT_NE(read(noK).find("calibration.cameras[0].K"), std::string::npos) << read(noK);
  std::string badR = y;
  badR.replace(badR.find("R_CV: [["), 8, "R_CV: [[2, ");
  EXPECT_NE(read(badR).find("R_CV"), std::string::npos) << read(badR);
}

// ---------------------------------------------------------------------------------------------
// A hand-made scene: flat grass with a pavement band and one trunk.

struct KnownScene {
  scenarios::Scenario sc;
  scenes::Scene scene;
  scenes::Mesh mesh;
};

KnownScene MakeKnownScene() {
  KnownScene k;
  k.sc.seed = 5;
  auto& g = k.scene.ground;
  g.x0 = -3, g.y0 = -8, g.cell = 0.05;
  g.nx = 521, g.ny = 321;  // x in [-3, 23], y in [-8, 8]
  g.z.assign(static_cast<size_t>(g.nx) * g.ny, 0.0f);
  g.ground_class.assign(g.z.size(), static_cast<uint8_t>(TerrainClass::kGrass));
  g.region_class.assign(g.z.size(), scenes::HeightField::kNoRegion);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x0 + i * g.cell;
      if (x >= 4.0 - 1e-9 && x < 5.0 - 1e-9)
        g.ground_class[static_cast<size_t>(j) * g.nx + i] =
            static_cast<uint8_t>(TerrainClass::kPavement);
    }
  scenes::Tree t;
  t.base = {8.0, -1.2, -0.05};
  t.trunk_radius = 0.25;
  t.trunk_height = 3.0;
  t.canopy = {{8.0, -1.2, 5.0}, {2.0, 2.0, 1.5}};
  k.scene.trees.push_back(t);
  k.scene.locale_id = "known";
  k.mesh = scenes::TriangulateScene(k.scene);
  return k;
}

TEST(CameraRender, KnownSceneGivesTheExpectedMaskAtProjectedPoints) {
  const KnownScene k = MakeKnownScene();
  CameraRig rig(k.sc, k.scene, k.mesh);
  const VehiclePose pose;  // at the origin, level
  const auto imgs = rig.RenderStop(pose, 0);
  const auto& cal = rig.calibration();
  int checked = 0;
  auto expect = [&](int cam, const Vec3& w, int cls, const char* what) {
    double u, v;
    const CameraFrame& f = cam == 0 ? imgs.left : imgs.right;
    if (!cal[cam].Project(VehicleFromWorld(pose, w), &u, &v)) return;
    if (u < 4 || v < 4 || u > cal[cam].width - 5 || v > cal[cam].height - 5) return;
    EXPECT_EQ(ClassAt(f, u, v), cls) << what << " at (" << w[0] << ", " << w[1] << ", " << w[2]
                                     << ") -> pixel (" << u << ", " << v << ") of camera " << cam;
    ++checked;
  };
  const int grass = static_cast<int>(TerrainClass::kGrass),
            pave = static_cast<int>(TerrainClass::kPavement);
  const int tree = static_cast<int>(TerrainClass::kTreeBig);
  for (int cam = 0; cam < 2; ++cam) {
    for (double y = -4; y <= 4; y += 0.5) {
      expect(cam, {3.5, y, 0}, grass, "grass");
      expect(cam, {4.5, y, 0}, pave, "pavement");
      expect(cam, {6.0, y, 0}, grass, "grass");
    }
    for (double z = 0.2; z <= 1.4; z += 0.2)
      expect(cam, {8.0 - 0.25, -1.2, z}, tree, "trunk front");
    expect(cam, {1000, 0, 150}, kNoClassIndex, "sky");
  }
  EXPECT_GE(checked, 40);
  // The trunk stands right of the path: the left camera (looking right) sees it.
  int trunk_px = cv::countNonZero(imgs.left.class_index == tree);
  EXPECT_GT(trunk_px, 3000);
  // Its width in the image matches the projection of its diameter (within 2 px).
  double u0, v0, u1, v1;
  ASSERT_TRUE(cal[0].Project(VehicleFromWorld(pose, {8.0, -1.2 + 0.25, 0.8}), &u0, &v0));
  ASSERT_TRUE(cal[0].Project(VehicleFromWorld(pose, {8.0, -1.2 - 0.25, 0.8}), &u1, &v1));
  const int row = static_cast<int>(std::lround((v0 + v1) / 2));
  int width = 0;
  for (int u = 0; u < imgs.left.class_index.cols; ++u)
    width += imgs.left.class_index.at<uint8_t>(row, u) == tree;
  EXPECT_NEAR(width, std::abs(u1 - u0), 2.5);
  // The pavement band's near edge (x = 4 m) on the ground below the left camera's optical axis.
  int edge_rows = 0;
  for (double y = -2.0; y <= -0.5; y += 0.5) {
    double u, v;
    ASSERT_TRUE(cal[0].Project(VehicleFromWorld(pose, {4.0, y, 0}), &u, &v));
    const int iu = static_cast<int>(std::lround(u));
    // Scanning up from the bottom: the first pavement pixel is within a pixel of v.
    int first = -1;
    for (int r = imgs.left.class_index.rows - 1; r >= 0; --r)
      if (imgs.left.class_index.at<uint8_t>(r, iu) == pave) {
        first = r;
        break;
      }
    EXPECT_NEAR(first, v, 1.0) << "pavement edge at y = " << y;
    ++edge_rows;
  }
  EXPECT_EQ(edge_rows, 4);
  const std::string out = std::string(LAGR_TEST_OUT) + "/camera_known_scene";
  fs::create_directories(out);
  triallog::WritePng(out + "/left.png", imgs.left.image);
  triallog::WritePng(out + "/left_mask.png", imgs.left.mask);
}

TEST(CameraRender, PitchedAndYawedPoseStillProjectsExactly) {
  const KnownScene k = MakeKnownScene();
  CameraRig rig(k.sc, k.scene, k.mesh);
  VehiclePose pose;
  pose.x = 0.7, pose.y = 0.3, pose.z = 0.02, pose.yaw = 0.12, pose.pitch = -0.03, pose.roll = 0.02;
  const auto f = rig.Render(0, pose, 0);
  const auto& cal = rig.calibration()[0];
  const int tree = static_cast<int>(TerrainClass::kTreeBig),
            pave = static_cast<int>(TerrainClass::kPavement);
  int n = 0;
  for (double z = 0.2; z <= 1.2; z += 0.25) {
    double u, v;
    // The point of the trunk's surface facing the camera.
    const Vec3 cam = WorldFromVehicle(pose, cal.PositionInVehicle());
    const double dx = cam[0] - 8.0, dy = cam[1] + 1.2, dn = std::hypot(dx, dy);
    ASSERT_TRUE(cal.Project(VehicleFromWorld(pose, {8.0 + 0.2 * dx / dn, -1.2 + 0.2 * dy / dn, z}),
                            &u, &v));
    EXPECT_EQ(ClassAt(f, u, v), tree) << z;
    ++n;
  }
  for (double y = -3; y <= 1; y += 1) {
    double u, v;
    if (!cal.Project(VehicleFromWorld(pose, {4.5, y, 0}), &u, &v) || u < 0 || u > 719 || v < 0 ||
        v > 486)
      continue;
    EXPECT_EQ(ClassAt(f, u, v), pave) << y;
    ++n;
  }
  EXPECT_GE(n, 7);
}

// ---------------------------------------------------------------------------------------------
// A thesis locale.

class LocaleCamera : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    loc_ = new Locale(LoadLocale("bramble1-1"));
    rig_ = new CameraRig(loc_->sc, loc_->scene, loc_->mesh);
  }
  static void TearDownTestSuite() {
    delete rig_;
    delete loc_;
  }
  static Locale* loc_;
  static CameraRig* rig_;
};
Locale* LocaleCamera::loc_ = nullptr;
CameraRig* LocaleCamera::rig_ = nullptr;

TEST_F(LocaleCamera, MasksHoldOnlyDocumentedColours) {
  std::map<uint32_t, int> allowed;
  for (auto c : scenarios::kAllClasses) {
    const auto b = scenes::ClassColorBgr(c);
    allowed[b[0] | b[1] << 8 | b[2] << 16] = static_cast<int>(c);
  }
  allowed[kNoClassBgr[0] | kNoClassBgr[1] << 8 | kNoClassBgr[2] << 16] = kNoClassIndex;
  const auto stops = Stops(loc_->scene);
  std::map<int, int64_t> seen;
  for (size_t s = 0; s < stops.size(); s += 3) {
    const auto imgs = rig_->RenderStop(stops[s], static_cast<int>(s));
    for (const CameraFrame* f : {&imgs.left, &imgs.right})
      for (int r = 0; r < f->mask.rows; ++r)
        for (int c = 0; c < f->mask.cols; ++c) {
          const auto& p = f->mask.at<cv::Vec3b>(r, c);
          const auto it = allowed.find(p[0] | p[1] << 8 | p[2] << 16);
          ASSERT_NE(it, allowed.end()) << "undocumented mask colour at (" << c << ", " << r << ")";
          ASSERT_EQ(it->second, f->class_index.at<uint8_t>(r, c));
          ++seen[it->second];
        }
  }
  // bramble1-1 shows pavement, grass-leaves, bramble, trees and sky.
  for (auto c : {TerrainClass::kPavement, TerrainClass::kGrassLeaves, TerrainClass::kBramble,
                 TerrainClass::kTreeBig})
    EXPECT_GT(seen[static_cast<int>(c)], 1000) << scenarios::ClassName(c);
  EXPECT_GT(seen[kNoClassIndex], 1000);
}

class LidarAgreement : public ::testing::TestWithParam<const char*> {};

TEST_P(LidarAgreement, LidarPointsLandOnPixelsOfTheirClass) {
  const Locale locale = LoadLocale(GetParam());
  const Locale* loc_ = &locale;
  CameraRig rig(loc_->sc, loc_->scene, loc_->mesh);
  CameraRig* rig_ = &rig;
  // Rays from the lidar's mount (the same mesh, cast by the lidar's Embree caster) through the
  // cameras' fields of view; each hit projected with the calibration must show its own class.
  const EmbreeCaster caster(loc_->mesh);
  const auto& cal = rig_->calibration();
  Vec3 lidar_v = {-0.10, 0.0, 1.05};
  for (const auto& m : loc_->sc.vehicle.mounts)
    if (m.name == "lidar") lidar_v = m.pos_m;
  const auto stops = Stops(loc_->scene);
  core::Rng rng(3, "test.camera.rays");
  int64_t total = 0, agree = 0, near_boundary = 0;
  std::map<int, std::array<int64_t, 2>> per_class;
  for (size_t s = 0; s < stops.size(); s += 2) {
    const VehiclePose& pose = stops[s];
    const auto imgs = rig_->RenderStop(pose, static_cast<int>(s));
    const Vec3 o = WorldFromVehicle(pose, lidar_v);
    std::vector<Ray> rays;
    for (int i = 0; i < 20000; ++i) {
      const double az = rng.Uniform(-38, 38) * kPi / 180, el = rng.Uniform(-26, 4) * kPi / 180;
      const Vec3 dv = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      const Vec3 dw = WorldFromVehicle(pose, dv);
      Ray r;
      r.org = {static_cast<float>(o[0]), static_cast<float>(o[1]), static_cast<float>(o[2])};
      r.dir = {static_cast<float>(dw[0] - pose.x), static_cast<float>(dw[1] - pose.y),
               static_cast<float>(dw[2] - pose.z)};
      r.tmin = 0.8f, r.tmax = 50.0f;
      rays.push_back(r);
    }
    std::vector<Hit> hits(rays.size());
    caster.Cast(rays, hits);
    for (int cam = 0; cam < 2; ++cam) {
      const CameraFrame& f = cam == 0 ? imgs.left : imgs.right;
      const cv::Mat near = NearBoundary(f.class_index, 3);
      for (size_t i = 0; i < rays.size(); ++i) {
        if (!hits[i].hit()) continue;
        const Vec3 p = {rays[i].org[0] + hits[i].t * rays[i].dir[0],
                        rays[i].org[1] + hits[i].t * rays[i].dir[1],
                        rays[i].org[2] + hits[i].t * rays[i].dir[2]};
        double u, v;
        if (!cal[cam].Project(VehicleFromWorld(pose, p), &u, &v)) continue;
        const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
        if (iu < 0 || iv < 0 || iu >= f.class_index.cols || iv >= f.class_index.rows) continue;
        if (near.at<uint8_t>(iv, iu)) {
          ++near_boundary;
          continue;
        }
        const int want = loc_->mesh.tri_class[hits[i].tri];
        const bool ok = f.class_index.at<uint8_t>(iv, iu) == want;
        ++total;
        agree += ok;
        ++per_class[want][0];
        per_class[want][1] += ok;
      }
    }
  }
  std::printf(
      "%s: lidar points on their own class: %lld of %lld (%.3f %%), %lld more within 3 px of a "
      "class boundary\n",
      GetParam(), static_cast<long long>(agree), static_cast<long long>(total),
      100.0 * agree / std::max<int64_t>(1, total), static_cast<long long>(near_boundary));
  for (const auto& [c, n] : per_class)
    std::printf("  %-12s %7lld points, %.3f %%\n",
                std::string(scenarios::ClassName(static_cast<TerrainClass>(c))).c_str(),
                static_cast<long long>(n[0]), 100.0 * n[1] / n[0]);
  EXPECT_GT(total, 20000);
  EXPECT_GE(static_cast<double>(agree) / total, 0.98);
}

INSTANTIATE_TEST_SUITE_P(Locales, LidarAgreement, ::testing::ValuesIn(kLocales),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST_F(LocaleCamera, RepeatedRendersAreByteIdenticalAndNoiseIsSeeded) {
  const auto stops = Stops(loc_->scene);
  const auto a = rig_->RenderStop(stops[1], 1);
  const auto b = rig_->RenderStop(stops[1], 1);
  EXPECT_EQ(Fnv(a.left.image), Fnv(b.left.image));
  EXPECT_EQ(Fnv(a.right.image), Fnv(b.right.image));
  EXPECT_EQ(Fnv(a.left.mask), Fnv(b.left.mask));
  // Another stop index: other noise, same mask.
  const auto c = rig_->RenderStop(stops[1], 2);
  EXPECT_NE(Fnv(a.left.image), Fnv(c.left.image));
  EXPECT_EQ(Fnv(a.left.mask), Fnv(c.left.mask));
  cv::Mat diff;
  cv::absdiff(a.left.image, c.left.image, diff);
  EXPECT_LT(cv::mean(diff)[0], 8.0);  // noise, not a different picture
}

// The hash of a fixed render.
uint64_t ReferenceRenderHash() {
  const Locale loc = LoadLocale("tree2-1");
  CameraRig rig(loc.sc, loc.scene, loc.mesh);
  const auto stops = Stops(loc.scene);
  const auto s = rig.RenderStop(stops[stops.size() / 2], 4);
  return Fnv(s.right.mask, Fnv(s.right.image, Fnv(s.left.mask, Fnv(s.left.image))));
}

// The child process of the next test (a fresh process, so Mesa reads LP_NUM_THREADS): writes
// ReferenceRenderHash() to $LAGR_CAMERA_HASH_OUT. Registered only when that variable is set, so
// no ordinary run lists it.
class CameraHashChild : public ::testing::Test {
 public:
  explicit CameraHashChild(std::string out) : out_(std::move(out)) {}
  void TestBody() override {
    std::ofstream f(out_);
    f << ReferenceRenderHash() << "\n";
    f.close();
    ASSERT_TRUE(f) << "cannot write " << out_;
  }

 private:
  std::string out_;
};

[[maybe_unused]] const bool kCameraHashChildRegistered = [] {
  const char* out = std::getenv("LAGR_CAMERA_HASH_OUT");
  if (!out || !*out) return false;
  const std::string o = out;
  ::testing::RegisterTest("CameraHashChild", "WriteHash", nullptr, nullptr, __FILE__, __LINE__,
                          [o]() -> ::testing::Test* { return new CameraHashChild(o); });
  return true;
}();

TEST(CameraDeterminism, SameBytesInFreshContextsAndAnyThreadCount) {
  const uint64_t here = ReferenceRenderHash();
  EXPECT_EQ(ReferenceRenderHash(), here) << "a fresh rig and context in the same process";
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  for (const char* threads : {"0", "1", "3"}) {
    const std::string file = (fs::temp_directory_path() /
                              ("lagr_cam_hash_" + std::to_string(::getpid()) + "_" + threads))
                                 .string();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      setenv("LP_NUM_THREADS", threads, 1);
      setenv("LAGR_CAMERA_HASH_OUT", file.c_str(), 1);
      execl(exe.c_str(), exe.c_str(), "--gtest_filter=CameraHashChild.WriteHash",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "child with LP_NUM_THREADS=" << threads;
    // The child ran its one test (a filter matching nothing also exits 0): the file exists.
    uint64_t there = 0;
    ASSERT_TRUE(std::ifstream(file) >> there)
        << "the child wrote no hash (LP_NUM_THREADS=" << threads << ")";
    fs::remove(file);
    EXPECT_EQ(there, here) << "LP_NUM_THREADS=" << threads;
  }
}

// ---------------------------------------------------------------------------------------------
// Appearance: statistics of a class differ more between locales than between stops of one.

struct ClassStats {
  std::vector<std::array<double, 3>> lab;  // per stop: mean CIE L*a*b* (OpenCV 8-bit scale)
  std::vector<double> energy;              // per stop: mean squared band-pass of grey
  std::vector<double> pixels;              // per stop: pixels of the class
};

TEST(CameraAppearance, LocalesDifferMoreThanStopsOfOneLocale) {
  std::map<int, std::map<std::string, ClassStats>> stats;  // class -> locale -> stats
  const std::string out = std::string(LAGR_TEST_OUT) + "/camera_locales";
  fs::create_directories(out);
  for (const char* id : kLocales) {
    const Locale loc = LoadLocale(id);
    CameraRig rig(loc.sc, loc.scene, loc.mesh);
    const auto stops = Stops(loc.scene);
    for (size_t s = 0; s < stops.size(); ++s) {
      const CameraFrame f = rig.Render(0, stops[s], 2 * s);
      if (s == 0 || s + 1 == stops.size()) {
        triallog::WritePng(out + "/" + id + "_stop" + std::to_string(s) + "_left.png", f.image);
        triallog::WritePng(out + "/" + id + "_stop" + std::to_string(s) + "_left_mask.png", f.mask);
      }
      const cv::Mat near = NearBoundary(f.class_index, 3);
      cv::Mat lab, grey, blur, hp;
      cv::cvtColor(f.image, lab, cv::COLOR_BGR2Lab);
      cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
      grey.convertTo(grey, CV_32F);
      // Texture energy: the band between 1 and 4 px (above the sensor noise).
      cv::Mat fine;
      cv::GaussianBlur(grey, fine, cv::Size(0, 0), 1.0);
      cv::GaussianBlur(grey, blur, cv::Size(0, 0), 4.0);
      hp = (fine - blur).mul(fine - blur);
      for (auto c : scenarios::kAllClasses) {
        const cv::Mat m = (f.class_index == static_cast<int>(c)) & ~near;
        if (cv::countNonZero(m) < 3000) continue;
        const cv::Scalar ml = cv::mean(lab, m);
        auto& st = stats[static_cast<int>(c)][id];
        st.lab.push_back({ml[0], ml[1], ml[2]});
        st.energy.push_back(cv::mean(hp, m)[0]);
        st.pixels.push_back(cv::countNonZero(m));
      }
    }
  }
  std::printf("%-12s %-11s %5s %22s %10s %9s\n", "class", "locale", "stops", "mean L*a*b* (8-bit)",
              "energy", "within");
  int compared = 0;
  for (const auto& [c, by_locale] : stats) {
    std::vector<std::array<double, 3>> means;
    std::vector<double> emeans;
    double within_lab = 0, within_e = 0;
    int nl = 0;
    for (const auto& [id, st] : by_locale) {
      if (st.lab.size() < 2) continue;
      // Pixel-weighted: a stop that sees little of the class (e.g. only the ground between
      // the stems of a thicket) counts little.
      double wsum = 0;
      for (double w : st.pixels) wsum += w;
      std::array<double, 3> m{0, 0, 0};
      double e = 0;
      for (size_t i = 0; i < st.lab.size(); ++i) {
        const double w = st.pixels[i] / wsum;
        for (int k = 0; k < 3; ++k) m[k] += w * st.lab[i][k];
        e += w * std::log(st.energy[i]);
      }
      e = std::exp(e);
      double wl = 0, we = 0;
      for (size_t i = 0; i < st.lab.size(); ++i) {
        const double w = st.pixels[i] / wsum;
        for (int k = 0; k < 3; ++k) wl += w * std::pow(st.lab[i][k] - m[k], 2);
        we += w * std::pow(std::log(st.energy[i] / e), 2);
      }
      std::printf("%-12s %-11s %5zu %7.1f %6.1f %6.1f %10.2f %5.1f/%.2f\n",
                  std::string(scenarios::ClassName(static_cast<TerrainClass>(c))).c_str(),
                  id.c_str(), st.lab.size(), m[0], m[1], m[2], e, std::sqrt(wl), std::sqrt(we));
      means.push_back(m);
      emeans.push_back(e);
      within_lab += wl, within_e += we;
      ++nl;
    }
    if (nl < 2) continue;
    std::array<double, 3> g{0, 0, 0};
    double ge = 0;
    for (int i = 0; i < nl; ++i) {
      for (int k = 0; k < 3; ++k) g[k] += means[i][k] / nl;
      ge += std::log(emeans[i]) / nl;
    }
    double between_lab = 0, between_e = 0;
    for (int i = 0; i < nl; ++i) {
      for (int k = 0; k < 3; ++k) between_lab += std::pow(means[i][k] - g[k], 2) / nl;
      between_e += std::pow(std::log(emeans[i]) - ge, 2) / nl;
    }
    const double bl = std::sqrt(between_lab), wl = std::sqrt(within_lab / nl);
    const double be = std::sqrt(between_e), we = std::sqrt(within_e / nl);
    std::printf(
        "%-12s %d locales: colour spread between locales %.1f vs within %.1f (ratio %.2f); "
        "log texture energy %.2f vs %.2f (ratio %.2f)\n",
        std::string(scenarios::ClassName(static_cast<TerrainClass>(c))).c_str(), nl, bl, wl,
        bl / wl, be, we, be / we);
    EXPECT_GT(bl, wl) << "mean colour of " << scenarios::ClassName(static_cast<TerrainClass>(c));
    EXPECT_GT(be, we) << "texture energy of " << scenarios::ClassName(static_cast<TerrainClass>(c));
    ++compared;
  }
  EXPECT_GE(compared, 2);
}

// ---------------------------------------------------------------------------------------------
// Failures.

TEST(GlContext, ImpossibleVersionThrowsAClearError) {
  try {
    GlContext ctx({9, 9});
    FAIL() << "created an OpenGL 9.9 context";
  } catch (const GlError& e) {
    EXPECT_NE(std::string(e.what()).find("9.9"), std::string::npos) << e.what();
  }
}

TEST(CameraRig, OversizedFramebufferThrowsInsteadOfABlackImage) {
  const KnownScene k = MakeKnownScene();
  scenarios::Scenario sc = k.sc;
  sc.cameras.width_px = 6000;  // 18000 px wide at supersample 3: more than llvmpipe's 16384
  sc.cameras.height_px = 100;
  sc.cameras.supersample = 3;
  sc.cameras.shadows = false;
  try {
    CameraRig rig(sc, k.scene, k.mesh);
    FAIL() << "an 18000 px wide render was accepted";
  } catch (const GlError& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_RENDERBUFFER_SIZE"), std::string::npos)
        << e.what();
  }
}

TEST(CameraRig, RejectsBrokenMeshesAndMissingMounts) {
  KnownScene k = MakeKnownScene();
  scenes::Mesh bad = k.mesh;
  bad.triangles[5][1] = static_cast<uint32_t>(bad.vertices.size());
  EXPECT_THROW(CameraRig(k.sc, k.scene, bad), std::invalid_argument);
  scenarios::Scenario sc = k.sc;
  sc.cameras.right.mount = "no-such-mount";
  EXPECT_THROW(CameraRig(sc, k.scene, k.mesh), std::invalid_argument);
}

}  // namespace
}  // namespace lagr::sensors
