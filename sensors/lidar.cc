#include "sensors/lidar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/geometry.h"
#include "core/rng.h"

namespace lagr::sensors {
namespace {

using core::kDeg;
using core::kPi;
constexpr double kGoldenAngle = 2.39996322972865332;  // pi (3 - sqrt 5)
constexpr int kMaxPasses = 8;  // surfaces a ray may pass through (foliage entries, exits)
constexpr uint32_t kScansPerBatch = 16;
constexpr double kMastHalfWidth = 0.03;  // the mast's radius in sim/lagr_model.cc

using M3 = core::Mat3;
using V3 = core::Vec3;
using core::Apply;
using core::Cross;
using core::Mul;
using core::Rpy;
using core::Rx;
using core::Ry;
using core::Unit;
using core::WrapPi;

uint64_t SplitMix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
// Uniform in [0, 1) from a key and indices: a pure function, so the same ray gets the same
// decision however the work is split.
double Uniform(uint64_t key, uint64_t a, uint64_t b, uint64_t c) {
  const uint64_t h = SplitMix(SplitMix(SplitMix(key ^ a) ^ b) ^ c);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Where one footprint ray ended.
struct RayEnd {
  float t = 0;
  uint32_t tri = kNoHit;
  float power = 0;
  float remission = 0;  // w * rho * cos(incidence)
};

}  // namespace

Pose6 PoseAt(const sim::Timeline& tl, double t) {
  const auto& s = tl.samples;
  if (s.empty()) throw std::invalid_argument("PoseAt: the timeline has no samples");
  auto pose = [](const sim::StateSample& a) {
    return Pose6{a.x, a.y, a.z, a.roll, a.pitch, a.yaw};
  };
  if (t <= s.front().t) return pose(s.front());
  if (t >= s.back().t) return pose(s.back());
  const auto it = std::upper_bound(s.begin(), s.end(), t,
                                   [](double v, const sim::StateSample& x) { return v < x.t; });
  const sim::StateSample& b = *it;
  const sim::StateSample& a = *(it - 1);
  const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  auto lerp = [u](double p, double q) { return p + u * (q - p); };
  auto alerp = [u](double p, double q) { return p + u * WrapPi(q - p); };
  return {lerp(a.x, b.x),        lerp(a.y, b.y),          lerp(a.z, b.z),
          alerp(a.roll, b.roll), alerp(a.pitch, b.pitch), alerp(a.yaw, b.yaw)};
}

bool HasLidar(const scenarios::Scenario& sc) {
  if (!sc.lidar.enabled) return false;
  for (const auto& m : sc.vehicle.mounts)
    if (m.name == sc.lidar.site) return true;
  return false;
}

WobblerLidar::WobblerLidar(const scenarios::LidarSpec& spec, const scenarios::VehicleSpec& veh,
                           uint64_t seed)
    : spec_(spec), seed_(seed) {
  const auto& sc = spec.scanner;
  beams_ = static_cast<int>(std::lround(sc.fov_deg / sc.resolution_deg)) + 1;
  bool found = false;
  for (const auto& m : veh.mounts)
    if (m.name == spec.site) p_vm_ = m.pos_m, found = true;
  if (!found)
    throw std::invalid_argument("WobblerLidar: the vehicle has no mount site '" + spec.site + "'");
  r_vm_ = Rpy(spec.rpy_deg[0] * kDeg, spec.rpy_deg[1] * kDeg, spec.rpy_deg[2] * kDeg);
  // The body as the MuJoCo model has it, and the mast (a cylinder there, its bounding box here).
  for (const auto& b : scenarios::VehicleBodyBoxes(veh)) vehicle_.push_back(b.box);
  vehicle_.push_back({{veh.mast_x_m - kMastHalfWidth, -kMastHalfWidth, veh.chassis_z_m[1]},
                      {veh.mast_x_m + kMastHalfWidth, kMastHalfWidth, veh.mast_height_m}});
  const int n = sc.beam_samples;
  samples_.push_back({0.0, 1.0, 0.0});
  for (int j = 1; j < n; ++j) {
    const double rho = std::sqrt((j - 0.5) / (n - 1));
    samples_.push_back({rho, std::cos(j * kGoldenAngle), std::sin(j * kGoldenAngle)});
  }
}

double WobblerLidar::BeamAngle(int b) const {
  return (-spec_.scanner.fov_deg / 2 + b * spec_.scanner.resolution_deg) * kDeg;
}

double WobblerLidar::FireTime(uint64_t scan, int b) const {
  return (static_cast<double>(scan) + b * spec_.scanner.resolution_deg / 360.0) /
         spec_.scanner.scan_rate_hz;
}

void WobblerLidar::MechanismAngles(double t, double* roll, double* pitch) const {
  const auto& w = spec_.wobbler;
  const double ph = 2 * kPi * t / w.period_s + w.phase_deg * kDeg;
  *roll = w.roll_amplitude_deg * kDeg * std::sin(ph);
  *pitch = w.pitch_amplitude_deg * kDeg * std::cos(ph);
}

void WobblerLidar::BeamInV(double t, int b, double org[3], double dir[3]) const {
  double roll, pitch;
  MechanismAngles(t, &roll, &pitch);
  const M3 r_vs = Mul(r_vm_, Mul(Rx(roll), Ry(pitch)));
  const double th = BeamAngle(b);
  const V3 head = Apply(r_vs, {0, 0, spec_.wobbler.scan_plane_offset_m});
  const V3 d = Apply(r_vs, {std::cos(th), std::sin(th), 0});
  for (int k = 0; k < 3; ++k) org[k] = p_vm_[k] + head[k], dir[k] = d[k];
}

// Per beam: the fire time, the mechanism angles, and the axis in V and in W.
struct WobblerLidar::Beam {
  double t;
  float roll, pitch;
  V3 org_v, dir_v, org_w, dir_w;
};

void WobblerLidar::WindowScans(double t_center, uint32_t* k0, uint32_t* k1) const {
  const double rate = spec_.scanner.scan_rate_hz;
  const double a = std::ceil((t_center - spec_.window_s / 2) * rate - 1e-9);
  const double b = std::ceil((t_center + spec_.window_s / 2) * rate - 1e-9);
  *k0 = static_cast<uint32_t>(std::max(0.0, a));
  *k1 = std::max(*k0, static_cast<uint32_t>(std::max(0.0, b)));
}

void WobblerLidar::MakeRays(uint32_t kb, uint32_t ke, const PoseFn& pose_fn,
                            std::vector<Beam>* beams_out, std::vector<Ray>* rays_out) const {
  const auto& sc = spec_.scanner;
  const int ns = static_cast<int>(samples_.size());
  const double half_div = std::tan(0.5 * sc.divergence_mrad * 1e-3);
  const double half_ap = 0.5 * sc.aperture_m;
  const float t_far =
      static_cast<float>(sc.range_max_m + 6 * sc.range_noise_m + sc.echo_separation_m);
  std::vector<Beam>& beams = *beams_out;
  std::vector<Ray>& rays = *rays_out;
  const size_t nbeam = static_cast<size_t>(ke - kb) * beams_;
  beams.resize(nbeam);
  rays.resize(nbeam * ns);
  // 1-3: rays of every footprint, in W, with the vehicle's own body as their far limit.
  for (uint32_t k = kb; k < ke; ++k) {
    for (int b = 0; b < beams_; ++b) {
      const size_t bi = static_cast<size_t>(k - kb) * beams_ + b;
      Beam& B = beams[bi];
      B.t = FireTime(k, b);
      double roll, pitch;
      MechanismAngles(B.t, &roll, &pitch);
      B.roll = static_cast<float>(roll), B.pitch = static_cast<float>(pitch);
      const M3 r_vs = Mul(r_vm_, Mul(Rx(roll), Ry(pitch)));
      const double th = BeamAngle(b);
      const V3 head = Apply(r_vs, {0, 0, spec_.wobbler.scan_plane_offset_m});
      for (int c = 0; c < 3; ++c) B.org_v[c] = p_vm_[c] + head[c];
      B.dir_v = Apply(r_vs, {std::cos(th), std::sin(th), 0});
      const V3 up = {r_vs[2], r_vs[5], r_vs[8]};  // S's z axis in V
      const V3 side = Cross(B.dir_v, up);
      const Pose6 P = pose_fn(B.t);
      const M3 r_wv = Rpy(P.roll, P.pitch, P.yaw);
      const V3 p_wv = {P.x, P.y, P.z};
      B.org_w = Apply(r_wv, B.org_v);
      for (int c = 0; c < 3; ++c) B.org_w[c] += p_wv[c];
      B.dir_w = Apply(r_wv, B.dir_v);
      for (int j = 0; j < ns; ++j) {
        const auto& s = samples_[j];
        V3 off, o, d;
        for (int c = 0; c < 3; ++c) off[c] = s[0] * (s[1] * up[c] + s[2] * side[c]);
        for (int c = 0; c < 3; ++c) o[c] = B.org_v[c] + half_ap * off[c];
        for (int c = 0; c < 3; ++c) d[c] = B.dir_v[c] + half_div * off[c];
        d = Unit(d);
        double t_block = std::numeric_limits<double>::infinity();
        for (const core::Box& box : vehicle_)
          t_block = std::min(t_block, core::RayBoxEntry(box, o, d));
        const V3 ow = Apply(r_wv, o), dw = Apply(r_wv, d);
        Ray& r = rays[bi * ns + j];
        for (int c = 0; c < 3; ++c) r.org[c] = static_cast<float>(ow[c] + p_wv[c]);
        for (int c = 0; c < 3; ++c) r.dir[c] = static_cast<float>(dw[c]);
        r.tmin = 0;
        r.tmax = std::min(t_far, static_cast<float>(t_block));
      }
    }
  }
}

std::vector<Ray> WobblerLidar::StopRays(const PoseFn& pose, double t_center) const {
  uint32_t k0, k1;
  WindowScans(t_center, &k0, &k1);
  std::vector<Beam> beams;
  std::vector<Ray> rays;
  MakeRays(k0, k1, pose, &beams, &rays);
  return rays;
}

LidarCloud WobblerLidar::ScanStop(const RayCaster& caster, const Pose6& pose, double t_center,
                                  int stop) const {
  return ScanStop(
      caster, [pose](double) { return pose; }, t_center, stop);
}

LidarCloud WobblerLidar::ScanStop(const RayCaster& caster, const PoseFn& pose_fn, double t_center,
                                  int stop) const {
  const auto& sc = spec_.scanner;
  const scenes::Mesh& mesh = caster.mesh();
  LidarCloud cloud;
  cloud.stop = stop;
  cloud.t_center = t_center;
  cloud.t_start = t_center - spec_.window_s / 2;
  cloud.t_end = t_center + spec_.window_s / 2;
  uint32_t k0, k1;
  WindowScans(t_center, &k0, &k1);
  cloud.first_scan = k0;
  cloud.scans = k1 > k0 ? k1 - k0 : 0;
  cloud.beams_fired = static_cast<uint64_t>(cloud.scans) * beams_;

  const int ns = static_cast<int>(samples_.size());
  const float weight = 1.0f / ns;
  const double p_min = sc.detection_reflectivity / (sc.detection_range_m * sc.detection_range_m);
  const uint64_t foliage_key = core::Rng(seed_, "sensors.lidar.foliage", stop).Next();
  core::Rng noise(seed_, "sensors.lidar.noise", static_cast<uint64_t>(stop));

  std::vector<Beam> beams;
  std::vector<Ray> rays;
  std::vector<Ray> cont_rays;
  std::vector<Hit> hits, cont_hits, prev;
  std::vector<uint32_t> cont_idx;
  std::vector<RayEnd> ends;

  for (uint32_t kb = k0; kb < k1; kb += kScansPerBatch) {
    const uint32_t ke = std::min(k1, kb + kScansPerBatch);
    const size_t nbeam = static_cast<size_t>(ke - kb) * beams_;
    MakeRays(kb, ke, pose_fn, &beams, &rays);
    hits.resize(rays.size());
    caster.Cast(rays, hits);

    // 4: through gaps in foliage, and out of the lobes and canopies left behind.
    std::vector<uint8_t> passes(rays.size(), 0);
    auto should_continue = [&](size_t i, const Hit& h) {
      if (!h.hit()) return false;
      const scenes::Part part = mesh.tri_part[h.tri];
      if (part != scenes::Part::kBushFoliage && part != scenes::Part::kCanopy) return false;
      const auto& d = rays[i].dir;
      const float along = d[0] * h.ng[0] + d[1] * h.ng[1] + d[2] * h.ng[2];
      if (along >= 0) return true;  // leaving a lobe or canopy
      const double tau = part == scenes::Part::kCanopy ? spec_.foliage_transmission.tree_big
                                                       : spec_.foliage_transmission.bush;
      const size_t bi = i / ns;
      const uint64_t scan = kb + bi / beams_, beam = bi % beams_;
      return Uniform(foliage_key, scan, beam * 64 + i % ns, passes[i]) < tau;
    };
    cont_idx.clear();
    for (size_t i = 0; i < rays.size(); ++i)
      if (should_continue(i, hits[i])) cont_idx.push_back(static_cast<uint32_t>(i));
    for (int round = 0; round < kMaxPasses && !cont_idx.empty(); ++round) {
      cont_rays.resize(cont_idx.size());
      prev.resize(cont_idx.size());
      cont_hits.resize(cont_idx.size());
      for (size_t q = 0; q < cont_idx.size(); ++q)
        cont_rays[q] = rays[cont_idx[q]], prev[q] = hits[cont_idx[q]];
      caster.CastPast(cont_rays, prev, cont_hits);
      std::vector<uint32_t> next;
      for (size_t q = 0; q < cont_idx.size(); ++q) {
        const uint32_t i = cont_idx[q];
        hits[i] = cont_hits[q];
        ++passes[i];
        if (should_continue(i, hits[i])) next.push_back(i);
      }
      cont_idx.swap(next);
    }
    // A ray still inside foliage after kMaxPasses ends there.

    // 5-6: echoes and measurements, beam by beam in firing order.
    ends.resize(ns);
    for (size_t bi = 0; bi < nbeam; ++bi) {
      int ne = 0;
      for (int j = 0; j < ns; ++j) {
        const Hit& h = hits[bi * ns + j];
        if (!h.hit()) continue;
        const auto& d = rays[bi * ns + j].dir;
        const float cosi = std::abs(d[0] * h.ng[0] + d[1] * h.ng[1] + d[2] * h.ng[2]);
        const auto cls = static_cast<scenarios::TerrainClass>(mesh.tri_class[h.tri]);
        const float rem = weight * static_cast<float>(spec_.reflectivity.Of(cls)) * cosi;
        const float r = std::max(h.t, 0.05f);
        ends[ne++] = {h.t, h.tri, rem / (r * r), rem};
      }
      if (ne == 0) continue;
      std::sort(ends.begin(), ends.begin() + ne, [](const RayEnd& a, const RayEnd& b) {
        return a.t < b.t || (a.t == b.t && a.tri < b.tri);
      });
      struct Echo {
        double range, power, remission_sum;
        uint32_t tri;
        float tri_power;
      };
      Echo echoes[64];
      int nech = 0;
      for (int e = 0; e < ne;) {
        Echo E{0, 0, 0, ends[e].tri, -1};
        int f = e;
        double wsum = 0;
        do {
          E.power += ends[f].power;
          wsum += ends[f].power * ends[f].t;
          if (ends[f].power > E.tri_power) E.tri_power = ends[f].power, E.tri = ends[f].tri;
          ++f;
        } while (f < ne && ends[f].t - ends[f - 1].t < sc.echo_separation_m);
        if (E.power > 0) {
          E.range = wsum / E.power;
          if (E.power >= p_min) echoes[nech++] = E;
        }
        e = f;
      }
      if (nech == 0) continue;
      const Beam& B = beams[bi];
      const uint32_t scan = kb + static_cast<uint32_t>(bi / beams_);
      const int b = static_cast<int>(bi % beams_);
      const int nret = (sc.max_returns >= 2 && nech >= 2) ? 2 : 1;
      LidarPoint pts[2];
      int kept = 0;
      for (int q = 0; q < nret; ++q) {
        const Echo& E = q == 0 ? echoes[0] : echoes[nech - 1];
        const double r_meas = E.range + noise.Normal(0.0, sc.range_noise_m);
        if (r_meas < sc.range_min_m || r_meas > sc.range_max_m) continue;
        LidarPoint& p = pts[kept++];
        p.x = static_cast<float>(B.org_v[0] + r_meas * B.dir_v[0]);
        p.y = static_cast<float>(B.org_v[1] + r_meas * B.dir_v[1]);
        p.z = static_cast<float>(B.org_v[2] + r_meas * B.dir_v[2]);
        p.t = B.t;
        p.range = static_cast<float>(r_meas);
        p.intensity = static_cast<float>(E.power * E.range * E.range);
        p.roll = B.roll, p.pitch = B.pitch;
        p.beam = static_cast<float>(BeamAngle(b));
        p.scan = scan;
        p.beam_index = static_cast<uint16_t>(b);
        p.ret = static_cast<uint8_t>(q + 1);
        p.cls = mesh.tri_class[E.tri];
        p.part = static_cast<uint8_t>(mesh.tri_part[E.tri]);
        p.object = mesh.tri_object[E.tri];
        p.true_range = static_cast<float>(E.range);
        for (int c = 0; c < 3; ++c)
          p.true_w[c] = static_cast<float>(B.org_w[c] + E.range * B.dir_w[c]);
      }
      for (int q = 0; q < kept; ++q) {
        pts[q].returns = static_cast<uint8_t>(kept);
        cloud.points.push_back(pts[q]);
      }
    }
  }
  return cloud;
}

}  // namespace lagr::sensors
