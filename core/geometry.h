#pragma once
// Rigid-body geometry, the one home: row-major 3x3 rotations, poses, boxes and the ray-box test.
// Naming follows "X_AB": the pose of frame B in frame A, so p_A = X_AB * p_B. Euler angles are
// R = Rz(yaw) Ry(pitch) Rx(roll) throughout (vehicle, lidar mount, cameras).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lagr::core {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  ///< row-major

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

inline Mat3 Identity3() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }
inline Mat3 Mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return c;
}
inline Vec3 Apply(const Mat3& m, const Vec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}
inline Mat3 Transpose(const Mat3& a) {
  return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]};
}
inline Mat3 Rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, c, -s, 0, s, c};
}
inline Mat3 Ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 1, 0, -s, 0, c};
}
inline Mat3 Rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c, -s, 0, s, c, 0, 0, 0, 1};
}
/// Rz(yaw) Ry(pitch) Rx(roll), angles in rad.
inline Mat3 Rpy(double roll, double pitch, double yaw) {
  return Mul(Rz(yaw), Mul(Ry(pitch), Rx(roll)));
}

inline Vec3 Add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 Scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double Norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
inline Vec3 Unit(const Vec3& a) {
  const double n = Norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

/// `a` wrapped into [-pi, pi).
inline double WrapPi(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

/// A pose of frame B in frame A: position (m) and R_AB = Rz(yaw) Ry(pitch) Rx(roll) (rad).
struct Pose6 {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  Mat3 R() const { return Rpy(roll, pitch, yaw); }
  Vec3 p() const { return {x, y, z}; }
};

/// A rigid transform X_AB: p_A = R * p_B + t.
struct Transform {
  Mat3 R = Identity3();
  Vec3 t{0, 0, 0};
  Vec3 operator*(const Vec3& p_B) const { return Add(Apply(R, p_B), t); }
  /// X_AB * X_BC = X_AC.
  Transform operator*(const Transform& X_BC) const {
    return {Mul(R, X_BC.R), Add(Apply(R, X_BC.t), t)};
  }
  Transform Inverse() const {
    const Mat3 Rt = Transpose(R);
    const Vec3 ti = Apply(Rt, t);
    return {Rt, {-ti[0], -ti[1], -ti[2]}};
  }
  static Transform Of(const Pose6& p) { return {p.R(), p.p()}; }
};

/// An axis-aligned box.
struct Box {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool Contains(const Vec3& p) const {
    for (int k = 0; k < 3; ++k)
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
    return true;
  }
};

/// Distance t >= 0 along the ray o + t d to where it enters `b` (0 when o is inside), or +inf
/// when it misses (slab test; components of d below 1e-15 count as parallel).
inline double RayBoxEntry(const Box& b, const Vec3& o, const Vec3& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[k] - o[k]) / d[k], c = (b.hi[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a), t1 = std::min(t1, c);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace lagr::core
