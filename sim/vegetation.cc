#include "sim/vegetation.h"

#include <algorithm>
#include <cmath>

#include "core/rng.h"

namespace lagr::sim {

using scenarios::TerrainClass;
namespace {
constexpr double kNoOverlap = -1e9;  // a bumper line beside an outline
}  // namespace

double StemReferenceRadius(const scenarios::StemClassParams& sp) {
  const double a = sp.radius_m[0], b = sp.radius_m[1];
  const double m4 =
      b - a < 1e-12 ? std::pow(a, 4) : (std::pow(b, 5) - std::pow(a, 5)) / (5 * (b - a));
  return std::pow(m4, 0.25);
}

VegetationModel::VegetationModel(const scenarios::Scenario& sc, const scenes::Scene& scene)
    : sc_(sc), scene_(scene), stems_(scene.stems.size()) {
  const auto& g = scene.ground;
  hx0_ = g.x0;
  hy0_ = g.y0;
  hnx_ = static_cast<int>((g.x1() - g.x0) / hash_cell_) + 2;
  hny_ = static_cast<int>((g.y1() - g.y0) / hash_cell_) + 2;
  hash_.resize(static_cast<size_t>(hnx_) * hny_);
  for (size_t i = 0; i < scene.stems.size(); ++i) {
    const auto& st = scene.stems[i];
    // Where the stem crosses the bumper's mid height (it leans).
    const int cx = std::clamp(static_cast<int>((st.base[0] - hx0_) / hash_cell_), 0, hnx_ - 1);
    const int cy = std::clamp(static_cast<int>((st.base[1] - hy0_) / hash_cell_), 0, hny_ - 1);
    hash_[static_cast<size_t>(cy) * hnx_ + cx].push_back(static_cast<int>(i));
  }
  bush_prev_pen_.assign(scene.bushes.size(), 0.0);
  bush_touched_.assign(scene.bushes.size(), false);
  // A stem is a cantilever clamped at its base: k = 3 E I / L^3 with I = pi r^4 / 4 at the lever
  // L from the base to the bumper contact. The class's stiffness_n_per_m is the mean over its
  // stems' radii (uniform in [r_min, r_max]) of a vertical stem loaded at the bumper's mid
  // height: r_ref^4 = E[r^4] = (r_max^5 - r_min^5) / (5 (r_max - r_min)).
  const auto& v = sc.vehicle;
  const double zc = 0.5 * (v.bumper_z_m[0] + v.bumper_z_m[1]) + 0.02;
  stem_k_.resize(scene.stems.size());
  for (size_t i = 0; i < scene.stems.size(); ++i) {
    const auto& st = scene.stems[i];
    const auto& sp = sc.classes.Stems(st.cls);
    const double r_ref = StemReferenceRadius(sp);
    const double h = st.tip[2] - st.base[2];
    const double len = std::hypot(st.tip[0] - st.base[0], st.tip[1] - st.base[1], h);
    const double u = std::clamp(zc / std::max(h, 1e-3), 0.0, 1.0);
    const double lever = std::max(0.05, u * len);
    stem_k_[i] = sp.stiffness_n_per_m * std::pow(st.radius / r_ref, 4) * std::pow(zc / lever, 3);
  }
}

void VegetationModel::BushPenetration(size_t b, double xb, double hw, double zb,
                                      const std::array<double, 2>& q_base, double c, double s,
                                      double px, double py, double* pen_outline,
                                      double* pen_core) const {
  const auto& bush = scene_.bushes[b];
  // Penetration of the bumper line into a circle of radius rad centred at q (V).
  auto circle = [&](const std::array<double, 2>& q, double rad) {
    const double dy = std::max(0.0, std::abs(q[1]) - hw);
    if (rad <= 0 || dy >= rad) return kNoOverlap;
    return xb - (q[0] - std::sqrt(rad * rad - dy * dy));
  };
  *pen_core = circle(q_base, bush.core_radius);
  if (bush.lobes.empty()) {  // no rendered outline: the bush's cylinder
    *pen_outline = circle(q_base, bush.radius);
    return;
  }
  // Each lobe's horizontal cross-section at the bumper's height: an ellipse with semi-axes
  // (rx, ry) s, taken as the circle of the same area.
  *pen_outline = kNoOverlap;
  for (const auto& lobe : bush.lobes) {
    const double dz = (zb - lobe.center[2]) / std::max(1e-6, lobe.radii[2]);
    if (std::abs(dz) >= 1) continue;
    const double rad = std::sqrt(lobe.radii[0] * lobe.radii[1] * (1 - dz * dz));
    const double dx = lobe.center[0] - px, dy = lobe.center[1] - py;
    *pen_outline = std::max(*pen_outline, circle({c * dx + s * dy, -s * dx + c * dy}, rad));
  }
}

void VegetationModel::QueryStems(const PlanarPose& p, std::vector<int>* out) const {
  const auto& v = sc_.vehicle;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  // Bumper front point in W; search a disc around it that covers the bumper and stem leans.
  const double bx = p.x + c * v.bumper_front_x_m, by = p.y + s * v.bumper_front_x_m;
  const double rad = v.bumper_width_m / 2 + 1.0;
  const int i0 = std::max(0, static_cast<int>((bx - rad - hx0_) / hash_cell_));
  const int i1 = std::min(hnx_ - 1, static_cast<int>((bx + rad - hx0_) / hash_cell_));
  const int j0 = std::max(0, static_cast<int>((by - rad - hy0_) / hash_cell_));
  const int j1 = std::min(hny_ - 1, static_cast<int>((by + rad - hy0_) / hash_cell_));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      for (int id : hash_[static_cast<size_t>(j) * hnx_ + i]) out->push_back(id);
}

VegetationForce VegetationModel::Update(double t, const PlanarPose& p, double travelled,
                                        double speed, std::vector<Event>* events) {
  const auto& v = sc_.vehicle;
  VegetationForce f;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  auto to_v = [&](double x, double y) {
    const double dx = x - p.x, dy = y - p.y;
    return std::array<double, 2>{c * dx + s * dy, -s * dx + c * dy};
  };
  const double xb = v.bumper_front_x_m, hw = v.bumper_width_m / 2;
  const double zb = 0.5 * (v.bumper_z_m[0] + v.bumper_z_m[1]);
  double fx = 0, moment = 0, bumper = 0;
  auto add_event = [&](const char* kind, int cls, double x, double y, double z, double value) {
    events->push_back({t, kind, std::string(scenarios::ClassName(static_cast<TerrainClass>(cls))),
                       x, y, z, value});
  };

  // New stem contacts at the bumper face.
  std::vector<int> cand;
  QueryStems(p, &cand);
  for (int id : cand) {
    auto& rt = stems_[id];
    if (rt.state != StemState::kFree) continue;
    const auto& st = scene_.stems[id];
    const double h = st.tip[2] - st.base[2];
    const double u = std::clamp((zb + 0.02) / std::max(h, 1e-3), 0.0, 1.0);
    const double sx = st.base[0] + u * (st.tip[0] - st.base[0]);
    const double sy = st.base[1] + u * (st.tip[1] - st.base[1]);
    const auto q = to_v(sx, sy);
    if (std::abs(q[1]) <= hw && q[0] <= xb && q[0] >= xb - 0.25 && h > v.bumper_z_m[0]) {
      rt.state = StemState::kBent;
      active_.push_back(id);
      add_event("stem_contact", static_cast<int>(st.cls), sx, sy, st.base[2] + u * h, 0);
    }
  }

  // Advance the active stems.
  size_t keep = 0;
  for (size_t a = 0; a < active_.size(); ++a) {
    const int id = active_[a];
    auto& rt = stems_[id];
    const auto& st = scene_.stems[id];
    const auto& sp = sc_.classes.Stems(st.cls);
    const double h = st.tip[2] - st.base[2];
    const double u = std::clamp((zb + 0.02) / std::max(h, 1e-3), 0.0, 1.0);
    const auto q =
        to_v(st.base[0] + u * (st.tip[0] - st.base[0]), st.base[1] + u * (st.tip[1] - st.base[1]));
    double force = 0, arm_y = q[1];
    bool on_bumper = false;
    switch (rt.state) {
      case StemState::kBent: {
        const double defl = xb - q[0];
        if (std::abs(q[1]) > hw + 0.05 || defl < 0) {
          rt.state = StemState::kGone;
        } else if (defl > sp.override_deflection_m) {
          rt.peak = stem_k_[id] * sp.override_deflection_m;
          core::Rng r(sc_.seed, "sim.vegetation.entangle", static_cast<uint64_t>(id));
          // Short growth on the ground strips (Scene::first_brush_stem on) slips under and
          // scrapes but is too short to hook onto the vehicle as the thicket's canes do.
          const bool can_hook = static_cast<size_t>(id) < scene_.first_brush_stem;
          if (can_hook && r.Uniform() < sp.entangle_probability) {
            rt.state = StemState::kEntangled;
            rt.anchor_s = travelled;
            add_event("stem_entangle", static_cast<int>(st.cls), st.base[0], st.base[1], st.base[2],
                      rt.peak);
          } else {
            rt.state = StemState::kScraping;
            add_event("stem_override", static_cast<int>(st.cls), st.base[0], st.base[1], st.base[2],
                      rt.peak);
          }
        } else {
          force = stem_k_[id] * defl;
          on_bumper = true;
          ++f.bent;
        }
        break;
      }
      case StemState::kScraping:
        if (q[0] < v.chassis_rear_x_m) {
          rt.state = StemState::kGone;
        } else {
          force = sp.scrape_drag_ratio * rt.peak * (speed > 0.005 ? 1.0 : speed / 0.005);
          force = std::max(0.0, force);
          ++f.scraping;
        }
        break;
      case StemState::kEntangled: {
        // A hooked stem can be drawn out by no more than its own length: then it is taut and
        // snaps (or its pull exceeds the break force first).
        const double stretch = travelled - rt.anchor_s;
        const double pull = sp.entangle_stiffness_n_per_m * stretch;
        const double len = std::hypot(st.tip[0] - st.base[0], st.tip[1] - st.base[1], h);
        if ((sp.entangle_break_n > 0 && pull > sp.entangle_break_n) || stretch > len) {
          rt.state = StemState::kGone;
          add_event("stem_snap", static_cast<int>(st.cls), st.base[0], st.base[1], st.base[2],
                    pull);
        } else {
          force = std::max(0.0, pull);
          ++f.entangled;
        }
        break;
      }
      default:
        break;
    }
    if (rt.state != StemState::kGone && rt.state != StemState::kFree) active_[keep++] = id;
    if (force > 0) {
      fx -= force;
      moment -= force * arm_y;  // force along -x at lateral offset y: moment about z = -y * F
      if (on_bumper) bumper += force;
      f.cls = static_cast<int>(st.cls);
    }
  }
  active_.resize(keep);

  // Bushes: penetration of the bumper line into the bush outline along V's x.
  for (size_t b = 0; b < scene_.bushes.size(); ++b) {
    const auto& bush = scene_.bushes[b];
    const auto q = to_v(bush.base[0], bush.base[1]);
    if (q[0] - bush.radius > xb + 0.05 || q[0] + bush.radius < xb - 1.0) continue;
    double pen = kNoOverlap, pen_core = kNoOverlap;
    BushPenetration(b, xb, hw, zb, q, c, s, p.x, p.y, &pen, &pen_core);
    pen = std::max(pen, pen_core);
    if (pen == kNoOverlap) continue;  // beside it
    const double rate = (pen - bush_prev_pen_[b]);
    bush_prev_pen_[b] = pen;
    if (pen <= 0) continue;
    if (!bush_touched_[b]) {
      bush_touched_[b] = true;
      add_event("stem_contact", static_cast<int>(TerrainClass::kBush), bush.base[0], bush.base[1],
                bush.base[2], 0);
    }
    const auto& bp = sc_.classes.bush;
    // The foliage yields until the bumper reaches the core, then the core's stiff spring.
    const double core = std::max(0.0, pen_core);
    double force = bp.foliage_stiffness_n_per_m * (pen - core) + bp.core_stiffness_n_per_m * core;
    const double vel = rate / sc_.physics.timestep_s;
    force += bp.damping_ns_per_m * vel * (core > 0 ? 1.0 : 0.2);
    force = std::max(0.0, force);
    const double arm = std::clamp(q[1], -hw, hw);
    fx -= force;
    moment -= force * arm;
    bumper += force;
    f.cls = static_cast<int>(TerrainClass::kBush);
  }

  f.force_v = {fx, 0};
  f.bumper_push_n = bumper;
  // Equivalent application point on the bumper line for the net force and moment.
  const double y_eq = std::abs(fx) > 1e-9 ? std::clamp(moment / fx, -hw, hw) : 0.0;
  f.point_v = {xb, y_eq, zb};
  return f;
}

}  // namespace lagr::sim
