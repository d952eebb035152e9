#include "scenes/scene.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "core/rng.h"
#include "scenes/random_fields.h"

namespace lagr::scenes {
namespace {

using core::Rng;
using scenarios::IsGround;
using scenarios::Scenario;

constexpr double kPi = 3.14159265358979323846;

double Clamp(double v, double lo, double hi) { return std::max(lo, std::min(hi, v)); }

}  // namespace

bool HeightField::Contains(double x, double y) const {
  return x >= x0 && x <= x1() && y >= y0 && y <= y1();
}

double HeightField::Height(double x, double y) const {
  const double fx = Clamp((x - x0) / cell, 0, nx - 1.000001);
  const double fy = Clamp((y - y0) / cell, 0, ny - 1.000001);
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double u = fx - i, v = fy - j;
  const size_t k = static_cast<size_t>(j) * nx + i;
  return (1 - v) * ((1 - u) * z[k] + u * z[k + 1]) + v * ((1 - u) * z[k + nx] + u * z[k + nx + 1]);
}

Vec3 HeightField::Normal(double x, double y) const {
  const double fx = Clamp((x - x0) / cell, 0, nx - 1.000001);
  const double fy = Clamp((y - y0) / cell, 0, ny - 1.000001);
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double u = fx - i, v = fy - j;
  const size_t k = static_cast<size_t>(j) * nx + i;
  const double dzdx = ((1 - v) * (z[k + 1] - z[k]) + v * (z[k + nx + 1] - z[k + nx])) / cell;
  const double dzdy = ((1 - u) * (z[k + nx] - z[k]) + u * (z[k + nx + 1] - z[k + 1])) / cell;
  const double n = std::sqrt(dzdx * dzdx + dzdy * dzdy + 1);
  return {-dzdx / n, -dzdy / n, 1 / n};
}

TerrainClass HeightField::GroundAt(double x, double y) const {
  const int i = static_cast<int>(std::lround(Clamp((x - x0) / cell, 0, nx - 1)));
  const int j = static_cast<int>(std::lround(Clamp((y - y0) / cell, 0, ny - 1)));
  return static_cast<TerrainClass>(ground_class[static_cast<size_t>(j) * nx + i]);
}

TerrainClass HeightField::StripAt(double x, double y) const {
  if (strip_class.empty()) return GroundAt(x, y);
  const int i = static_cast<int>(std::lround(Clamp((x - x0) / cell, 0, nx - 1)));
  const int j = static_cast<int>(std::lround(Clamp((y - y0) / cell, 0, ny - 1)));
  return static_cast<TerrainClass>(strip_class[static_cast<size_t>(j) * nx + i]);
}

bool HeightField::RegionAt(double x, double y, TerrainClass* cls) const {
  const int i = static_cast<int>(std::lround(Clamp((x - x0) / cell, 0, nx - 1)));
  const int j = static_cast<int>(std::lround(Clamp((y - y0) / cell, 0, ny - 1)));
  const uint8_t r = region_class[static_cast<size_t>(j) * nx + i];
  if (r == kNoRegion) return false;
  if (cls) *cls = static_cast<TerrainClass>(r);
  return true;
}

namespace {

/// Builds a Scene in steps, one method each. The steps run in the order of the original
/// construction, and so does every random draw in them, so the same scenario and seed give the
/// same scene.
class SceneBuilder {
 public:
  explicit SceneBuilder(const Scenario& sc) : sc_(sc) {}
  Scene Build();

 private:
  void LayOutGrid();            // path, waypoints, grid extent
  void PlaceStripBoundaries();  // wavy strip boundaries, each strip holding a moving interval
  void PaintStrips();           // ground class of every cell from the boundaries
  void PaintPatches();          // ground patches beside the path
  void PaintInclusions();       // patches of another ground class inside the strips
  void ShapeHeights();          // undulation plus class roughness; start at height 0
  void OutlineRegion();         // wavy outline of the above-ground region
  void PlaceAboveGround();      // stems, bushes or trees in the region
  void PlaceOffPath();          // off-path objects clear of the path and of each other
  void PlaceBrush();            // short growth in patches on the ground strips

  void MarkDisc(double xc, double yc, double rad, TerrainClass cls);
  // Stems in a region given by a predicate and a depth function (vegSoft, bramble).
  void PlaceStems(TerrainClass cls, double bx0, double bx1, double by0, double by1,
                  const std::function<bool(double, double)>& inside,
                  const std::function<double(double, double)>& depth_of, uint64_t stream);
  void PlaceBush(Rng& r, double xc, double yc, double rad);
  void PlaceTree(Rng& r, double xc, double yc, double trunk_r);

  double cx(int i) const { return s_.ground.x0 + i * s_.ground.cell; }
  double cy(int j) const { return s_.ground.y0 + j * s_.ground.cell; }
  double front_x(double y) const { return f0_ + front_w_[0](y) - front_w_[0](0); }
  bool in_region(double x, double y) const {
    const auto& ag = sc_.locale.above_ground;
    return x >= front_x(y) && x <= front_x(y) + ag.depth_m + back_w_[0](y) &&
           std::abs(y) <= ag.width_m / 2 + side_w_[0](x);
  }

  const Scenario& sc_;
  Scene s_;
  double x_end_ = 0, half_track_ = 0, f0_ = 0;
  std::vector<Wobble> wob_;  // one per strip boundary
  std::vector<double> bx_;   // position of each boundary on the centre line, before its wobble
  std::vector<Wobble> front_w_, back_w_, side_w_;  // one each (Wobble has no default): the outline
  cv::Mat clump_;         // log-normal stem-density multiplier per cell (clumps and gaps)
  double clump_max_ = 1;  // its cap
  double Clump(double x, double y) const;
};

Scene SceneBuilder::Build() {
  LayOutGrid();
  PlaceStripBoundaries();
  PaintStrips();
  PaintPatches();
  PaintInclusions();
  ShapeHeights();
  OutlineRegion();
  PlaceAboveGround();
  PlaceOffPath();
  PlaceBrush();
  return std::move(s_);
}

void SceneBuilder::LayOutGrid() {
  const Scenario& sc = sc_;
  const auto& loc = sc_.locale;
  const auto& ter = loc.terrain;
  const auto& veh = sc_.vehicle;
  Scene& s = s_;
  HeightField& g = s_.ground;
  const auto& ag = loc.above_ground;
  s.locale_id = loc.id;
  s.above_ground = ag.cls;
  const double L = loc.path_length_m;
  s.path.length_m = L;
  s.path.region_front_x = L + veh.bumper_front_x_m + ag.gap_m;
  for (double x = L; x > 1e-6; x -= sc.trial.waypoint_spacing_m) s.path.waypoints_x.push_back(x);
  std::reverse(s.path.waypoints_x.begin(), s.path.waypoints_x.end());

  // Grid.
  g.cell = ter.cell_m;
  g.x0 = -ter.behind_m;
  g.y0 = -ter.half_width_m;
  x_end_ = s.path.region_front_x + ag.depth_m + ter.ahead_m;
  g.nx = static_cast<int>(std::ceil((x_end_ - g.x0) / g.cell)) + 1;
  g.ny = static_cast<int>(std::ceil(2 * ter.half_width_m / g.cell)) + 1;
  const size_t ncell = static_cast<size_t>(g.nx) * g.ny;
  g.z.assign(ncell, 0.f);
  g.ground_class.assign(ncell, 0);
  g.region_class.assign(ncell, HeightField::kNoRegion);
  g.strip_class.assign(ncell, 0);
}

void SceneBuilder::PlaceStripBoundaries() {
  const Scenario& sc = sc_;
  const auto& loc = sc_.locale;
  const auto& ter = loc.terrain;
  const auto& veh = sc_.vehicle;
  const uint64_t seed = sc_.seed;
  Scene& s = s_;
  // Strip boundaries crossing the path, each with its own waviness. A strip must hold at least
  // one whole moving interval with the whole vehicle (casters to front wheels) on it.
  const size_t nstrips = loc.ground.size();
  std::vector<double> nominal(nstrips > 0 ? nstrips - 1 : 0);
  {
    double acc = 0;
    for (size_t i = 0; i + 1 < nstrips; ++i) nominal[i] = acc += loc.ground[i].length_m;
  }
  std::vector<Wobble>& wob = wob_;
  std::vector<double>& bx = bx_;
  bx.assign(nominal.size(), 0.0);
  std::vector<double> stops = {0.0};
  for (double w : s.path.waypoints_x) stops.push_back(w);
  half_track_ = veh.wheel_track_m / 2 + veh.wheel_width_m;
  const double half_track = half_track_;
  const double rear = veh.caster_x_m - veh.caster_radius_m, front = veh.wheel_radius_m;
  auto crossing = [&](size_t i, double b, bool want_max) {
    double v = want_max ? -1e9 : 1e9;
    for (double y = -half_track; y <= half_track + 1e-9; y += half_track / 8) {
      const double x = b + wob[i](y);
      v = want_max ? std::max(v, x) : std::min(v, x);
    }
    return v;
  };
  // Does some moving interval keep the whole vehicle between boundaries lo_b and hi_b?
  auto strip_clean = [&](double lo_b, double hi_b) {
    for (size_t m = 0; m + 1 < stops.size(); ++m)
      if (stops[m] + rear >= lo_b && stops[m + 1] + front <= hi_b) return true;
    return false;
  };
  for (size_t i = 0; i < nominal.size(); ++i) {
    Rng r(seed, "scenes.boundary", i);
    wob.emplace_back(r, ter.boundary_wobble_m, ter.boundary_wobble_wavelength_m);
  }
  for (size_t i = 0; i < nominal.size(); ++i) {
    Rng r(seed, "scenes.boundary_jitter", i);
    bool ok = false;
    for (int attempt = 0; attempt < 40 && !ok; ++attempt) {
      const double j = attempt < 39 ? r.Uniform(-1, 1) * ter.boundary_jitter_m : 0.0;
      const double b = nominal[i] + j;
      const double lo = i == 0 ? -1e9 : crossing(i - 1, bx[i - 1], true);
      ok = strip_clean(lo, crossing(i, b, false));
      if (ok) bx[i] = b;
    }
    if (!ok) {
      std::ostringstream m;
      m << "locale " << loc.id << ": ground strip " << i << " ("
        << scenarios::ClassName(loc.ground[i].cls)
        << ") cannot hold a whole moving interval; make locale.ground[" << i
        << "].length_m longer (>= " << 2 * sc.trial.waypoint_spacing_m + (front - rear) + 1.0
        << " m)";
      throw std::runtime_error(m.str());
    }
  }
  if (!nominal.empty()) {
    const size_t last = nominal.size() - 1;
    if (!strip_clean(crossing(last, bx[last], true), 1e9)) {
      std::ostringstream m;
      m << "locale " << loc.id << ": the last ground strip ("
        << scenarios::ClassName(loc.ground.back().cls)
        << ") cannot hold a whole moving interval; shorten the strips before it";
      throw std::runtime_error(m.str());
    }
  }
  for (size_t i = 0; i < nominal.size(); ++i) s.path.boundaries_x.push_back(bx[i] + wob[i](0));
}

void SceneBuilder::PaintStrips() {
  const auto& loc = sc_.locale;
  HeightField& g = s_.ground;
  const std::vector<Wobble>& wob = wob_;
  const std::vector<double>& bx = bx_;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      size_t strip = 0;
      while (strip < bx.size() && cx(i) > bx[strip] + wob[strip](cy(j))) ++strip;
      g.ground_class[static_cast<size_t>(j) * g.nx + i] =
          static_cast<uint8_t>(loc.ground[strip].cls);
      g.strip_class[static_cast<size_t>(j) * g.nx + i] =
          static_cast<uint8_t>(loc.ground[strip].cls);
    }
  }
}

void SceneBuilder::PaintPatches() {
  const auto& loc = sc_.locale;
  const uint64_t seed = sc_.seed;
  HeightField& g = s_.ground;
  const double half_track = half_track_, x_end = x_end_;
  // Ground patches beside the path (clutter), with wavy outlines.
  for (size_t p = 0; p < loc.patches.size(); ++p) {
    const auto& ps = loc.patches[p];
    Rng r(seed, "scenes.patches", p);
    for (int k = 0; k < ps.count; ++k) {
      const double rad = r.Uniform(ps.radius_m[0], ps.radius_m[1]);
      const double side = r.Uniform() < 0.5 ? -1 : 1;
      const double lo = half_track + ps.min_offset_m + rad;
      const double yc = side * (lo + r.Uniform() * std::max(0.0, ps.max_offset_m - lo));
      const double xc = r.Uniform(g.x0 + rad, x_end - rad);
      double ph[3], am[3];
      for (int q = 0; q < 3; ++q) ph[q] = r.Uniform(0, 2 * kPi), am[q] = r.Uniform(0, 0.12);
      const int i0 = std::max(0, static_cast<int>((xc - 1.5 * rad - g.x0) / g.cell));
      const int i1 = std::min(g.nx - 1, static_cast<int>((xc + 1.5 * rad - g.x0) / g.cell) + 1);
      const int j0 = std::max(0, static_cast<int>((yc - 1.5 * rad - g.y0) / g.cell));
      const int j1 = std::min(g.ny - 1, static_cast<int>((yc + 1.5 * rad - g.y0) / g.cell) + 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const double dx = cx(i) - xc, dy = cy(j) - yc;
          const double th = std::atan2(dy, dx);
          double rr = rad;
          for (int q = 0; q < 3; ++q) rr *= 1 + am[q] * std::cos((q + 2) * th + ph[q]);
          if (dx * dx + dy * dy <= rr * rr && std::abs(cy(j)) > half_track + ps.min_offset_m)
            g.ground_class[static_cast<size_t>(j) * g.nx + i] = static_cast<uint8_t>(ps.cls);
        }
    }
  }
}

void SceneBuilder::PaintInclusions() {
  HeightField& g = s_.ground;
  const auto& incl = sc_.locale.inclusions;
  for (size_t k = 0; k < incl.size(); ++k) {
    const auto& in = incl[k];
    if (in.fraction <= 0) continue;
    Rng r(sc_.seed, "scenes.inclusions", k);
    const cv::Mat field = BlobField(r, g.nx, g.ny, g.cell, in.size_m);
    const double z_open = UpperQuantile(in.fraction);
    const auto within = static_cast<uint8_t>(in.within);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = static_cast<size_t>(j) * g.nx + i;
        if (g.strip_class[c] == within && g.ground_class[c] == within &&
            field.at<double>(j, i) > z_open)
          g.ground_class[c] = static_cast<uint8_t>(in.cls);
      }
  }
}

void SceneBuilder::ShapeHeights() {
  const Scenario& sc = sc_;
  const auto& loc = sc_.locale;
  const auto& ter = loc.terrain;
  const uint64_t seed = sc_.seed;
  HeightField& g = s_.ground;
  // Heights: smooth undulation plus class roughness blended across boundaries.
  {
    Rng r(seed, "scenes.undulation");
    struct Wave {
      double kx, ky, phi;
    };
    std::vector<Wave> waves;
    for (int q = 0; q < 16; ++q) {
      const double lambda = ter.undulation_wavelength_m * r.Uniform(1.0, 4.0);
      const double th = r.Uniform(0, 2 * kPi);
      waves.push_back({2 * kPi / lambda * std::cos(th), 2 * kPi / lambda * std::sin(th),
                       r.Uniform(0, 2 * kPi)});
    }
    const double amp = ter.undulation_m * std::sqrt(2.0 / waves.size());
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double h = 0;
        for (const auto& w : waves) h += std::cos(w.kx * cx(i) + w.ky * cy(j) + w.phi);
        g.z[static_cast<size_t>(j) * g.nx + i] = static_cast<float>(amp * h);
      }
  }
  const int blur = 2 * static_cast<int>(std::lround(0.15 / g.cell)) + 1;
  for (auto cls : {TerrainClass::kGrass, TerrainClass::kGrassLeaves, TerrainClass::kPavement}) {
    cv::Mat mask(g.ny, g.nx, CV_64F);
    bool any = false;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const bool in =
            g.ground_class[static_cast<size_t>(j) * g.nx + i] == static_cast<uint8_t>(cls);
        mask.at<double>(j, i) = in ? 1.0 : 0.0;
        any |= in;
      }
    if (!any) continue;
    const auto& gp = sc.classes.Ground(cls);
    const double gd = gp.roughness_gd_n0_cm3 * 1e-6 * ter.roughness_scale, n0 = 0.1;
    const double n_lo = 0.5, n_hi = 0.5 / g.cell;
    // Variance of an ISO 8608 profile between n_lo and n_hi: integral of Gd(n0) (n/n0)^-w dn.
    const double w = gp.roughness_w;
    const double var =
        std::abs(w - 1) < 1e-9
            ? gd * n0 * std::log(n_hi / n_lo)
            : gd * std::pow(n0, w) * (std::pow(n_lo, 1 - w) - std::pow(n_hi, 1 - w)) / (w - 1);
    Rng r(seed, "scenes.roughness", static_cast<uint64_t>(cls));
    cv::Mat field = RoughnessField(r, g.nx, g.ny, g.cell, w, n_lo, n_hi, std::sqrt(var));
    cv::blur(mask, mask, cv::Size(blur, blur), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        g.z[static_cast<size_t>(j) * g.nx + i] +=
            static_cast<float>(mask.at<double>(j, i) * field.at<double>(j, i));
  }

  // Keep the start at height 0 so W's origin is on the ground.
  {
    const double z00 = g.Height(0, 0);
    for (auto& z : g.z) z = static_cast<float>(z - z00);
  }
}

void SceneBuilder::OutlineRegion() {
  const auto& ter = sc_.locale.terrain;
  Rng wr(sc_.seed, "scenes.region_outline");
  front_w_.emplace_back(wr, ter.boundary_wobble_m, ter.boundary_wobble_wavelength_m);
  back_w_.emplace_back(wr, ter.boundary_wobble_m, ter.boundary_wobble_wavelength_m);
  side_w_.emplace_back(wr, ter.boundary_wobble_m, ter.boundary_wobble_wavelength_m);
  f0_ = s_.path.region_front_x;
  // Clumps and gaps of the stem vegetation: a log-normal multiplier of mean 1, capped at 3 sigma.
  const double sig = ter.clumping;
  if (sig > 0) {
    HeightField& g = s_.ground;
    Rng cr(sc_.seed, "scenes.clumps");
    clump_ = BlobField(cr, g.nx, g.ny, g.cell, ter.clump_size_m);
    clump_max_ = std::exp(3 * sig - sig * sig / 2);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double& c = clump_.at<double>(j, i);
        c = std::min(clump_max_, std::exp(sig * c - sig * sig / 2));
      }
  }
}

double SceneBuilder::Clump(double x, double y) const {
  const HeightField& g = s_.ground;
  const int i = static_cast<int>(std::lround(Clamp((x - g.x0) / g.cell, 0, g.nx - 1)));
  const int j = static_cast<int>(std::lround(Clamp((y - g.y0) / g.cell, 0, g.ny - 1)));
  return clump_.empty() ? 1.0 : clump_.at<double>(j, i);
}

void SceneBuilder::MarkDisc(double xc, double yc, double rad, TerrainClass cls) {
  HeightField& g = s_.ground;
  for (int j = std::max(0, static_cast<int>((yc - rad - g.y0) / g.cell));
       j <= std::min(g.ny - 1, static_cast<int>((yc + rad - g.y0) / g.cell) + 1); ++j)
    for (int i = std::max(0, static_cast<int>((xc - rad - g.x0) / g.cell));
         i <= std::min(g.nx - 1, static_cast<int>((xc + rad - g.x0) / g.cell) + 1); ++i)
      if (std::hypot(cx(i) - xc, cy(j) - yc) <= rad)
        g.region_class[static_cast<size_t>(j) * g.nx + i] = static_cast<uint8_t>(cls);
}

void SceneBuilder::PlaceStems(TerrainClass cls, double bx0, double bx1, double by0, double by1,
                              const std::function<bool(double, double)>& inside,
                              const std::function<double(double, double)>& depth_of,
                              uint64_t stream) {
  const Scenario& sc = sc_;
  const auto& ter = sc_.locale.terrain;
  const uint64_t seed = sc_.seed;
  HeightField& g = s_.ground;
  Scene& s = s_;
  const auto& sp = sc.classes.Stems(cls);
  Rng r(seed, "scenes.stems", stream);
  const double max_depth = bx1 - bx0;
  const double dmax = (sp.density_per_m2 + sp.density_gain_per_m2_per_m * max_depth) *
                      ter.stem_density_scale * clump_max_;
  const uint64_t n = r.Poisson(dmax * (bx1 - bx0) * (by1 - by0));
  for (uint64_t k = 0; k < n; ++k) {
    const double x = r.Uniform(bx0, bx1), y = r.Uniform(by0, by1);
    const double u = r.Uniform();
    const double h = r.Uniform(sp.height_m[0], sp.height_m[1]);
    const double rad = r.Uniform(sp.radius_m[0], sp.radius_m[1]);
    const double lean = r.Uniform(0, sp.lean_deg) * kPi / 180, az = r.Uniform(0, 2 * kPi);
    if (!inside(x, y)) continue;
    const double d = (sp.density_per_m2 + sp.density_gain_per_m2_per_m * depth_of(x, y)) *
                     ter.stem_density_scale * Clump(x, y);
    if (u * dmax > d) continue;
    const double z = g.Height(x, y) - 0.02;
    Stem st{cls,
            {x, y, z},
            {x + h * std::sin(lean) * std::cos(az), y + h * std::sin(lean) * std::sin(az),
             z + h * std::cos(lean)},
            rad};
    s.stems.push_back(st);
  }
}

void SceneBuilder::PlaceBush(Rng& r, double xc, double yc, double rad) {
  const Scenario& sc = sc_;
  HeightField& g = s_.ground;
  Scene& s = s_;
  const auto& bp = sc.classes.bush;
  Bush b;
  b.base = {xc, yc, g.Height(xc, yc)};
  b.radius = rad;
  b.height = r.Uniform(bp.height_m[0], bp.height_m[1]);
  b.core_radius = std::max(0.05, rad - bp.foliage_depth_m);
  for (int q = 0; q < bp.lobes; ++q) {
    const double lr = rad * r.Uniform(0.45, 0.65);
    const double off = (rad - lr) * std::sqrt(r.Uniform());
    const double th = r.Uniform(0, 2 * kPi);
    const double lz = b.height * r.Uniform(0.25, 0.4);
    b.lobes.push_back(
        {{xc + off * std::cos(th), yc + off * std::sin(th), b.base[2] + b.height - lz},
         {lr, lr, lz}});
  }
  // The lobe that defines the outline on the robot's side.
  b.lobes.push_back({{xc, yc, b.base[2] + b.height * 0.45}, {rad, rad, b.height * 0.45}});
  MarkDisc(xc, yc, rad, TerrainClass::kBush);
  s.bushes.push_back(std::move(b));
}

void SceneBuilder::PlaceTree(Rng& r, double xc, double yc, double trunk_r) {
  const Scenario& sc = sc_;
  HeightField& g = s_.ground;
  Scene& s = s_;
  const auto& tp = sc.classes.tree_big;
  Tree t;
  t.base = {xc, yc, g.Height(xc, yc) - 0.05};
  t.trunk_radius = trunk_r;
  t.trunk_height = r.Uniform(tp.trunk_height_m[0], tp.trunk_height_m[1]);
  const double cr = r.Uniform(tp.canopy_radius_m[0], tp.canopy_radius_m[1]);
  const double ch = r.Uniform(tp.canopy_height_m[0], tp.canopy_height_m[1]);
  t.canopy = {
      {xc + r.Uniform(-0.3, 0.3), yc + r.Uniform(-0.3, 0.3), t.base[2] + t.trunk_height + ch / 2},
      {cr, cr * r.Uniform(0.8, 1.2), ch / 2}};
  MarkDisc(xc, yc, trunk_r, TerrainClass::kTreeBig);
  s.trees.push_back(t);
}

void SceneBuilder::PlaceAboveGround() {
  const Scenario& sc = sc_;
  const auto& loc = sc_.locale;
  const auto& ter = loc.terrain;
  const uint64_t seed = sc_.seed;
  HeightField& g = s_.ground;
  const auto& ag = loc.above_ground;
  const double f0 = f0_;
  switch (ag.cls) {
    case TerrainClass::kVegSoft:
    case TerrainClass::kBramble: {
      const double bx0 = f0 - 3 * ter.boundary_wobble_m - 0.5;
      const double bx1 = f0 + ag.depth_m + 3 * ter.boundary_wobble_m + 0.5;
      const double by = ag.width_m / 2 + 3 * ter.boundary_wobble_m + 0.5;
      PlaceStems(
          ag.cls, bx0, bx1, -by, by, [this](double x, double y) { return in_region(x, y); },
          [&](double x, double y) { return std::max(0.0, x - front_x(y)); }, 0);
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          if (in_region(cx(i), cy(j)))
            g.region_class[static_cast<size_t>(j) * g.nx + i] = static_cast<uint8_t>(ag.cls);
      break;
    }
    case TerrainClass::kBush: {
      Rng r(seed, "scenes.bushes");
      const auto& bp = sc.classes.bush;
      const double mean_r = (bp.radius_m[0] + bp.radius_m[1]) / 2;
      for (double row = 0; row < ag.depth_m; row += 1.7 * mean_r) {
        // The centre-line bush of the first row is the one the robot drives into.
        for (int side = 0; side < 2; ++side)
          for (double y = side == 0 ? 0.0 : -1.7 * mean_r; std::abs(y) <= ag.width_m / 2;
               y += side == 0 ? 1.7 * mean_r : -1.7 * mean_r) {
            const double rad = r.Uniform(bp.radius_m[0], bp.radius_m[1]);
            const bool target = row == 0 && y == 0.0;
            const double yy = target ? 0.0 : y + r.Uniform(-0.2, 0.2) * mean_r;
            const double xx = front_x(yy) + row + rad + (target ? 0.0 : r.Uniform(0, 0.3));
            PlaceBush(r, xx, yy, rad);
          }
      }
      break;
    }
    case TerrainClass::kTreeBig: {
      Rng r(seed, "scenes.trees");
      const auto& tp = sc.classes.tree_big;
      for (double row = 0; row < ag.depth_m; row += tp.spacing_m) {
        for (int side = 0; side < 2; ++side)
          for (double y = side == 0 ? 0.0 : -tp.spacing_m; std::abs(y) <= ag.width_m / 2;
               y += side == 0 ? tp.spacing_m : -tp.spacing_m) {
            const double tr = r.Uniform(tp.trunk_radius_m[0], tp.trunk_radius_m[1]);
            const bool target = row == 0 && y == 0.0;
            const double yy = target ? 0.0 : y + r.Uniform(-0.3, 0.3) * tp.spacing_m;
            const double xx = front_x(yy) + row + tr + (target ? 0.0 : r.Uniform(0, 1.0));
            PlaceTree(r, xx, yy, tr);
          }
      }
      break;
    }
    default:
      break;
  }
}

void SceneBuilder::PlaceOffPath() {
  const Scenario& sc = sc_;
  const auto& loc = sc_.locale;
  const uint64_t seed = sc_.seed;
  HeightField& g = s_.ground;
  const double half_track = half_track_, L = loc.path_length_m;
  // Off-path above-ground objects, kept clear of the path and of each other.
  struct Disc {
    double x, y, r;
  };
  std::vector<Disc> taken;
  for (size_t p = 0; p < loc.off_path.size(); ++p) {
    const auto& op = loc.off_path[p];
    Rng r(seed, "scenes.off_path", p);
    for (int k = 0; k < op.count; ++k) {
      for (int attempt = 0; attempt < 50; ++attempt) {
        double rad;
        switch (op.cls) {
          case TerrainClass::kTreeBig:
            rad = r.Uniform(sc.classes.tree_big.trunk_radius_m[0],
                            sc.classes.tree_big.trunk_radius_m[1]);
            break;
          case TerrainClass::kBush:
            rad = r.Uniform(sc.classes.bush.radius_m[0], sc.classes.bush.radius_m[1]);
            break;
          default:
            rad = r.Uniform(0.8, 2.0);
        }
        const double side = r.Uniform() < 0.5 ? -1 : 1;
        const double lo = half_track + op.min_offset_m + rad;
        const double yc = side * (lo + r.Uniform() * std::max(0.0, op.max_offset_m - lo));
        const double xc = r.Uniform(0.5, L);
        // Nothing grows through the pavement.
        bool clash = in_region(xc, yc) || g.GroundAt(xc, yc) == TerrainClass::kPavement;
        for (const auto& d : taken) clash |= std::hypot(d.x - xc, d.y - yc) < d.r + rad + 0.5;
        if (clash) continue;
        taken.push_back({xc, yc, rad});
        if (op.cls == TerrainClass::kTreeBig) {
          PlaceTree(r, xc, yc, rad);
        } else if (op.cls == TerrainClass::kBush) {
          PlaceBush(r, xc, yc, rad);
        } else {
          auto inside = [&](double x, double y) { return std::hypot(x - xc, y - yc) <= rad; };
          PlaceStems(
              op.cls, xc - rad, xc + rad, yc - rad, yc + rad, inside,
              [&](double x, double y) { return std::max(0.0, rad - std::hypot(x - xc, y - yc)); },
              1000 + p * 100 + k);
          MarkDisc(xc, yc, rad, op.cls);
        }
        break;
      }
    }
  }
}

void SceneBuilder::PlaceBrush() {
  HeightField& g = s_.ground;
  s_.first_brush_stem = s_.stems.size();
  const auto& brush = sc_.locale.brush;
  for (size_t k = 0; k < brush.size(); ++k) {
    const auto& b = brush[k];
    if (b.fraction <= 0) continue;
    Rng fr(sc_.seed, "scenes.brush_field", k);
    const cv::Mat field = BlobField(fr, g.nx, g.ny, g.cell, b.size_m);
    const double z_open = UpperQuantile(b.fraction);
    const auto& sp = sc_.classes.Stems(b.cls);
    const auto within = static_cast<uint8_t>(b.within);
    const double per_cell = b.density_per_m2 * g.cell * g.cell;
    Rng r(sc_.seed, "scenes.brush_stems", k);
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = static_cast<size_t>(j) * g.nx + i;
        if (g.strip_class[c] != within || g.region_class[c] != HeightField::kNoRegion ||
            field.at<double>(j, i) <= z_open || in_region(cx(i), cy(j)))
          continue;
        g.region_class[c] = static_cast<uint8_t>(b.cls);
        for (uint64_t n = r.Poisson(per_cell); n > 0; --n) {
          const double x = cx(i) + r.Uniform(-0.5, 0.5) * g.cell;
          const double y = cy(j) + r.Uniform(-0.5, 0.5) * g.cell;
          const double h = r.Uniform(b.height_m[0], b.height_m[1]);
          const double rad = r.Uniform(sp.radius_m[0], sp.radius_m[1]);
          const double lean = r.Uniform(0, sp.lean_deg) * kPi / 180, az = r.Uniform(0, 2 * kPi);
          const double z = g.Height(x, y) - 0.02;
          s_.stems.push_back({b.cls,
                              {x, y, z},
                              {x + h * std::sin(lean) * std::cos(az),
                               y + h * std::sin(lean) * std::sin(az), z + h * std::cos(lean)},
                              rad});
        }
      }
  }
}

}  // namespace

Scene BuildScene(const Scenario& sc) { return SceneBuilder(sc).Build(); }

}  // namespace lagr::scenes
