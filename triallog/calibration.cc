#include "triallog/calibration.h"

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "core/config_io.h"
#include "core/format.h"
#include "core/geometry.h"
#include "triallog/trial_log.h"

namespace lagr::triallog {
namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& msg) {
  throw std::runtime_error(key + ": " + msg);
}

double Number(const YAML::Node& n, const std::string& key) {
  if (!n || !n.IsScalar()) Fail(key, "expected a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) Fail(key, "must be finite");
    return v;
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + n.Scalar() + "'");
  }
}

// A list of `n` numbers.
std::vector<double> Numbers(const YAML::Node& n, size_t count, const std::string& key) {
  if (!n || !n.IsSequence() || n.size() != count)
    Fail(key, "expected a list of " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (size_t i = 0; i < count; ++i) v.push_back(Number(n[i], key + "[" + std::to_string(i) + "]"));
  return v;
}

// A 3 x 3 matrix written as three rows of three numbers, row-major.
std::array<double, 9> Matrix3(const YAML::Node& n, const std::string& key) {
  if (!n || !n.IsSequence() || n.size() != 3) Fail(key, "expected three rows of three numbers");
  std::array<double, 9> m{};
  for (int i = 0; i < 3; ++i) {
    const auto row = Numbers(n[i], 3, key + "[" + std::to_string(i) + "]");
    for (int j = 0; j < 3; ++j) m[3 * i + j] = row[j];
  }
  return m;
}

// Fixed precision of the calibration text, no "-0".
std::string Fmt(double v) { return core::General(v, 10); }

// The OpenCV forms of a calibration: K, D (1 x 5), R, rvec, t (3 x 1), all CV_64F.
struct CvCamera {
  cv::Mat K, D, R, rvec, t;
};
CvCamera ToCv(const CameraCalibration& c) {
  CvCamera o;
  o.K = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  o.D = cv::Mat(1, 5, CV_64F);
  for (int j = 0; j < 5; ++j) o.D.at<double>(0, j) = c.dist[j];
  o.R = cv::Mat(3, 3, CV_64F);
  for (int i = 0; i < 9; ++i) o.R.at<double>(i / 3, i % 3) = c.R_CV[i];
  o.t = (cv::Mat_<double>(3, 1) << c.t_CV[0], c.t_CV[1], c.t_CV[2]);
  cv::Rodrigues(o.R, o.rvec);
  return o;
}

// The position of the `calibration` entry named by a key path such as
// "calibration.cameras[1].K" in the file: the deepest node that exists.
std::string KeyPosition(const YAML::Node& root, const std::string& path, const std::string& key) {
  YAML::Node n = root["calibration"];
  if (!n) return path;
  YAML::Mark m = n.Mark();
  const std::string rest = key.substr(std::min(key.size(), std::string("calibration").size()));
  size_t i = 0;
  while (i < rest.size() && n) {
    YAML::Node next;
    if (rest[i] == '.') {
      size_t j = i + 1;
      while (j < rest.size() && rest[j] != '.' && rest[j] != '[') ++j;
      if (!n.IsMap()) break;
      next = n[rest.substr(i + 1, j - i - 1)];
      i = j;
    } else if (rest[i] == '[') {
      const size_t j = rest.find(']', i);
      if (j == std::string::npos || !n.IsSequence()) break;
      const size_t idx = std::stoul(rest.substr(i + 1, j - i - 1));
      if (idx >= n.size()) break;
      next = n[idx];
      i = j + 1;
    } else {
      break;
    }
    if (!next) break;
    n = next;
    m = n.Mark();
  }
  return core::MarkPosition(path, m);
}

}  // namespace

std::vector<CameraCalibration> ReadCalibration(const YAML::Node& cal) {
  const std::string root = "calibration";
  if (!cal || !cal.IsMap()) Fail(root, "expected a mapping");
  const YAML::Node cams = cal["cameras"];
  if (!cams || !cams.IsSequence() || cams.size() == 0)
    Fail(root + ".cameras", "expected a list of cameras");
  std::vector<CameraCalibration> out;
  for (size_t i = 0; i < cams.size(); ++i) {
    const std::string key = root + ".cameras[" + std::to_string(i) + "]";
    const YAML::Node c = cams[i];
    if (!c.IsMap()) Fail(key, "expected a mapping");
    CameraCalibration k;
    if (!c["name"] || !c["name"].IsScalar()) Fail(key + ".name", "missing");
    k.name = c["name"].Scalar();
    if (c["mount"] && c["mount"].IsScalar()) k.mount = c["mount"].Scalar();
    const auto size = Numbers(c["image_size_px"], 2, key + ".image_size_px");
    if (size[0] < 1 || size[1] < 1 || size[0] != std::floor(size[0]) ||
        size[1] != std::floor(size[1]))
      Fail(key + ".image_size_px", "must be two positive integers");
    k.width = static_cast<int>(size[0]);
    k.height = static_cast<int>(size[1]);
    const auto K = Matrix3(c["K"], key + ".K");
    if (!(K[0] > 0) || !(K[4] > 0)) Fail(key + ".K", "focal lengths must be > 0");
    // No skew: the model (and cv::projectPoints) has none, so a non-zero one would be dropped.
    if (K[1] != 0 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
      Fail(key + ".K", "must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
    k.fx = K[0], k.cx = K[2], k.fy = K[4], k.cy = K[5];
    const auto d = Numbers(c["distortion"], 5, key + ".distortion");
    for (int j = 0; j < 5; ++j) k.dist[j] = d[j];
    k.R_CV = Matrix3(c["R_CV"], key + ".R_CV");
    const auto& R = k.R_CV;
    double worst = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double dot =
            R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
        worst = std::max(worst, std::abs(dot - (i == j ? 1.0 : 0.0)));
      }
    const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                       R[2] * (R[3] * R[7] - R[4] * R[6]);
    if (!(worst <= 1e-6) || det < 0)
      Fail(key + ".R_CV", "must be a rotation (orthonormal, determinant +1)");
    const auto t = Numbers(c["t_CV_m"], 3, key + ".t_CV_m");
    k.t_CV = {t[0], t[1], t[2]};
    out.push_back(std::move(k));
  }
  return out;
}

std::vector<CameraCalibration> ReadCalibrationFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw TrialLogError(path + ": error: " + e.what());
  }
  try {
    return ReadCalibration(root["calibration"]);
  } catch (const std::runtime_error& e) {
    // e.what() is "key: message"; the key locates the entry in the file.
    const std::string what = e.what();
    const std::string key = what.substr(0, what.find(": "));
    throw TrialLogError(KeyPosition(root, path, key) + ": error: " + what);
  }
}

const CameraCalibration& FindCamera(const std::vector<CameraCalibration>& cams,
                                    const std::string& name) {
  for (const auto& c : cams)
    if (c.name == name) return c;
  std::string known;
  for (const auto& c : cams) known += (known.empty() ? "" : ", ") + c.name;
  throw std::runtime_error("calibration: no camera '" + name +
                           "' (cameras: " + (known.empty() ? "none" : known) + ")");
}

std::vector<cv::Point2d> ProjectPoints(const CameraCalibration& cam,
                                       const std::vector<cv::Point3d>& pts,
                                       std::vector<uint8_t>* in_front) {
  std::vector<cv::Point2d> px;
  if (in_front) in_front->assign(pts.size(), 0);
  if (pts.empty()) return px;
  const CvCamera k = ToCv(cam);
  cv::projectPoints(pts, k.rvec, k.t, k.K, k.D, px);
  if (in_front)
    for (size_t i = 0; i < pts.size(); ++i)
      (*in_front)[i] = cam.CameraFromVehicle({pts[i].x, pts[i].y, pts[i].z})[2] > 0 ? 1 : 0;
  return px;
}

Vec3 CameraCalibration::CameraFromVehicle(const Vec3& X) const {
  const Vec3 r = core::Apply(R_CV, X);
  return {r[0] + t_CV[0], r[1] + t_CV[1], r[2] + t_CV[2]};
}

Vec3 CameraCalibration::PositionInVehicle() const {
  const Vec3 p = core::Apply(core::Transpose(R_CV), t_CV);
  return {-p[0], -p[1], -p[2]};
}

std::array<double, 2> CameraCalibration::Distort(double x, double y) const {
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
          y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

bool CameraCalibration::Undistort(double xd, double yd, double* xo, double* yo) const {
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  double x = xd, y = yd;
  for (int it = 0; it < 60; ++it) {
    const auto d = Distort(x, y);
    const double ex = d[0] - xd, ey = d[1] - yd;
    if (std::abs(ex) < 1e-13 && std::abs(ey) < 1e-13) {
      *xo = x, *yo = y;
      return true;
    }
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dr = k1 + r2 * (2 * k2 + 3 * k3 * r2);
    const double a = radial + 2 * x * x * dr + 2 * p1 * y + 6 * p2 * x;
    const double b = 2 * x * y * dr + 2 * p1 * x + 2 * p2 * y;
    const double c = b;
    const double e = radial + 2 * y * y * dr + 6 * p1 * y + 2 * p2 * x;
    const double det = a * e - b * c;
    if (std::abs(det) < 1e-12) return false;
    x -= (e * ex - b * ey) / det;
    y -= (-c * ex + a * ey) / det;
  }
  const auto d = Distort(x, y);
  if (std::abs(d[0] - xd) < 1e-12 && std::abs(d[1] - yd) < 1e-12) {
    *xo = x, *yo = y;
    return true;
  }
  return false;
}

bool CameraCalibration::Project(const Vec3& X_V, double* u, double* v) const {
  const Vec3 c = CameraFromVehicle(X_V);
  if (!(c[2] > 1e-9)) return false;
  const auto d = Distort(c[0] / c[2], c[1] / c[2]);
  *u = fx * d[0] + cx;
  *v = fy * d[1] + cy;
  return true;
}

std::string CalibrationYaml(const std::vector<CameraCalibration>& cams) {
  std::string o;
  o += "calibration:  # OpenCV pinhole + distortion; camera frame C: x right, y down, z forward; "
       "X_C = R_CV X_V + t_CV\n";
  o += "  cameras:\n";
  for (const auto& c : cams) {
    o += "    - name: " + c.name + "\n";
    o += "      mount: " + c.mount + "\n";
    o += "      image_size_px: [" + std::to_string(c.width) + ", " + std::to_string(c.height) +
         "]\n";
    o += "      K: [[" + Fmt(c.fx) + ", 0, " + Fmt(c.cx) + "], [0, " + Fmt(c.fy) + ", " +
         Fmt(c.cy) + "], [0, 0, 1]]\n";
    o += "      distortion: [" + Fmt(c.dist[0]) + ", " + Fmt(c.dist[1]) + ", " + Fmt(c.dist[2]) +
         ", " + Fmt(c.dist[3]) + ", " + Fmt(c.dist[4]) + "]  # k1, k2, p1, p2, k3\n";
    o += "      R_CV: [";
    for (int i = 0; i < 3; ++i) {
      o += i ? ", [" : "[";
      for (int j = 0; j < 3; ++j) o += (j ? ", " : "") + Fmt(c.R_CV[3 * i + j]);
      o += "]";
    }
    o += "]\n";
    o += "      t_CV_m: [" + Fmt(c.t_CV[0]) + ", " + Fmt(c.t_CV[1]) + ", " + Fmt(c.t_CV[2]) + "]\n";
  }
  return o;
}

}  // namespace lagr::triallog
