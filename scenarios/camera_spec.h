#pragma once
// Configuration of the Pixim camera pair and of the locale's appearance (SPEC.md §5; thesis
// §3.3, §6.3; DESIGN.md "per-locale variation"). Owned by the camera model (sensors/camera.h)
// and the texture generator (scenes/appearance.h); every number has a documented default and
// unit.
//
// Camera frame C (OpenCV): x right, y down, z forward along the optical axis. A camera's pose in
// the vehicle frame V: its origin at its mount site (VehicleSpec::mounts), its axes
//   R_VC = Rz(yaw) * Ry(pitch) * Rx(roll) * R_0,   R_0 = [x_C = -y_V, y_C = -z_V, z_C = x_V],
// so yaw 0, pitch 0, roll 0 looks along V's x; yaw > 0 turns the view left, pitch > 0 down, roll
// > 0 turns the camera's right side down. The thesis's pair is cross-eyed: the left camera
// (mounted at y > 0) looks right (yaw < 0), the right camera looks left.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "scenarios/config_io.h"

namespace lagr::scenarios {

/// Texture generators, by what they draw. Ground classes use the first three, stem classes
/// the next two, bushes and canopies `foliage`, trunks `bark`.
inline constexpr std::array<const char*, 7> kTextureNames = {
    "blades", "leaf-litter", "asphalt", "stems", "canes", "foliage", "bark"};

/// One camera of the pair.
struct CameraUnitSpec {
  std::string mount = "camera-left";
  double yaw_deg = -18.2;
  double pitch_deg = 10.0;
  double roll_deg = 0.0;
  double hfov_deg = 35.5;
  std::array<double, 2> principal_offset_px = {0.0, 0.0};
  std::array<double, 5> distortion = {-0.17, 0.11, 0.0004, -0.0006, 0.0};
  template <class V>
  void Visit(V& v) {
    v.Field("mount", mount, {"mount site in vehicle.mounts: the camera's optical centre"});
    v.Field("yaw_deg", yaw_deg,
            {"heading of the optical axis about V's z, + = left (the left camera looks right: < 0)",
             "deg", Between(-180, 180)});
    v.Field("pitch_deg", pitch_deg,
            {"tilt of the optical axis, + = down", "deg", Between(-89, 89)});
    v.Field("roll_deg", roll_deg,
            {"rotation about the optical axis, + = the camera's right side down", "deg",
             Between(-45, 45)});
    v.Field("hfov_deg", hfov_deg,
            {"horizontal field of view of the pinhole model before distortion: fx = width_px / 2 "
             "/ tan(hfov_deg / 2)",
             "deg", Range{0, 170, true, true}});
    v.Field("principal_offset_px", principal_offset_px,
            {"principal point minus the image centre ((width-1)/2, (height-1)/2), [x, y]", "px",
             Between(-200, 200)});
    v.Field("distortion", distortion,
            {"OpenCV lens distortion [k1, k2, p1, p2, k3] applied to the rendered pinhole image",
             "", Between(-5, 5)});
  }
};

/// Image formation after the optics: exposure, sensor noise and the Pixim's HDR tone curve.
/// Linear radiance x (1 = a white surface in full sun at exposure_ev 0) becomes
/// x' = x * 2^exposure_ev * vignette + noise, then the output value
/// y = log(1 + hdr_compression * x') / log(1 + hdr_compression), clipped to [0, 1], 8 bits.
struct CameraSensorSpec {
  double hdr_compression = 6.0;
  double read_noise = 0.003;
  double shot_noise = 0.0005;
  double vignetting = 0.2;
  bool noise = true;
  template <class V>
  void Visit(V& v) {
    v.Field("hdr_compression", hdr_compression,
            {"k of the logarithmic tone curve (larger = more highlight compression)", "",
             Between(0.01, 100)});
    v.Field("read_noise", read_noise,
            {"std of the signal-independent noise, in linear units of full scale", "",
             Between(0, 0.2)});
    v.Field("shot_noise", shot_noise,
            {"photon noise: variance = shot_noise * linear signal", "", Between(0, 0.1)});
    v.Field("vignetting", vignetting,
            {"relative brightness loss at the image corners (cos^4-like fall-off)", "",
             Between(0, 0.9)});
    v.Field("noise", noise, {"add sensor noise (seeded per stop and camera)"});
  }
};

/// The sun: a directional light.
struct SunSpec {
  double azimuth_deg = 200.0;
  double elevation_deg = 45.0;
  std::array<double, 3> color_rgb = {1.0, 0.96, 0.9};
  double irradiance = 1.0;
  template <class V>
  void Visit(V& v) {
    v.Field("azimuth_deg", azimuth_deg,
            {"direction towards the sun, counter-clockwise from W's x (the path direction)", "deg",
             Between(-360, 360)});
    v.Field("elevation_deg", elevation_deg,
            {"sun height above the horizon", "deg", Between(2, 90)});
    v.Field("color_rgb", color_rgb, {"linear RGB colour of sunlight", "", Between(0, 2)});
    v.Field("irradiance", irradiance,
            {"sunlight on a surface facing the sun (1 = the reference of exposure_ev 0)", "",
             Between(0, 3)});
  }
};

/// Sky: the background, the ambient light and the haze.
struct SkySpec {
  std::array<double, 3> zenith_rgb = {0.30, 0.45, 0.80};
  std::array<double, 3> horizon_rgb = {0.75, 0.82, 0.92};
  double ambient = 0.45;
  double haze_m = 400.0;
  std::array<double, 3> backdrop_rgb = {0.05, 0.07, 0.035};
  double treeline_deg = 4.0;
  template <class V>
  void Visit(V& v) {
    v.Field("zenith_rgb", zenith_rgb, {"linear radiance of the sky overhead", "", Between(0, 4)});
    v.Field("horizon_rgb", horizon_rgb,
            {"linear radiance of the sky at the horizon", "", Between(0, 4)});
    v.Field("ambient", ambient,
            {"skylight on an upward-facing surface, relative to the sun's irradiance 1", "",
             Between(0, 3)});
    v.Field("haze_m", haze_m,
            {"distance at which aerial haze reaches 63 % of the horizon colour", "m",
             Between(10, 100000)});
    v.Field("backdrop_rgb", backdrop_rgb,
            {"linear radiance of the distant land and tree line beyond the modelled terrain "
             "(unlabelled: painted with the no-class colour)",
             "", Between(0, 4)});
    v.Field("treeline_deg", treeline_deg,
            {"mean height of the distant tree line above the horizon; 0 = none", "deg",
             Between(0, 30)});
  }
};

/// How one class looks: a texture generator and its colours (HSV of the sRGB-encoded albedo:
/// hue in degrees, saturation and value in [0, 1]).
struct ClassLookSpec {
  std::string texture = "blades";
  std::array<double, 3> color_hsv = {95, 0.55, 0.45};
  std::array<double, 3> alt_hsv = {45, 0.40, 0.60};
  std::array<double, 3> jitter_hsv = {8, 0.10, 0.15};
  double feature_m = 0.04;
  double tile_m = 1.5;
  /// Names of the generators this class may use (set by the owner; not read from YAML).
  std::vector<std::string> allowed;
  template <class V>
  void Visit(V& v) {
    v.Field("texture", texture,
            {"texture generator: blades, leaf-litter, asphalt (ground); stems, canes (stem "
             "classes); foliage (bush, canopy); bark (trunk)"});
    v.Field("color_hsv", color_hsv,
            {"main element colour [hue_deg, saturation, value]: blades, leaves, asphalt, stems, "
             "leaves of foliage, bark",
             "", Between(0, 360)});
    v.Field("alt_hsv", alt_hsv,
            {"secondary element colour: dead blades, leaf litter, hay and cracks, dry stems, "
             "dark leaves, lichen",
             "", Between(0, 360)});
    v.Field("jitter_hsv", jitter_hsv,
            {"random spread of each element's colour", "", Between(0, 180)});
    v.Field(
        "feature_m", feature_m,
        {"element size: blade or leaf length, aggregate grain, stem colour banding, bark furrow "
         "spacing",
         "m", Between(0.001, 2)});
    v.Field("tile_m", tile_m,
            {"side of the repeating texture tile on the ground (ground classes only)", "m",
             Between(0.25, 20)});
    for (int k = 1; k < 3; ++k) {
      v.Require(color_hsv[k] <= 1, "color_hsv", "saturation and value must be in [0, 1]");
      v.Require(alt_hsv[k] <= 1, "alt_hsv", "saturation and value must be in [0, 1]");
    }
    bool known = false, ok = allowed.empty();
    for (const char* n : kTextureNames) known |= texture == n;
    for (const auto& a : allowed) ok |= texture == a;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (!known) {
      std::string all;
      for (const char* n : kTextureNames) all += (all.empty() ? "" : ", ") + std::string(n);
      v.Require(false, "texture", "unknown texture '" + texture + "'; known: " + all);
    } else {
      v.Require(ok, "texture", "texture '" + texture + "' cannot dress this class; use " + list);
    }
  }
};

inline ClassLookSpec MakeLook(std::vector<std::string> allowed, std::array<double, 3> c,
                              std::array<double, 3> alt, std::array<double, 3> jit, double feature,
                              double tile = 1.5) {
  ClassLookSpec l;
  l.texture = allowed.front();
  l.allowed = std::move(allowed);
  l.color_hsv = c;
  l.alt_hsv = alt;
  l.jitter_hsv = jit;
  l.feature_m = feature;
  l.tile_m = tile;
  return l;
}

/// Per-class looks. Keys are the class names; `canopy` dresses treeBig's canopy, `treeBig` its
/// trunk.
struct ClassLooksSpec {
  ClassLookSpec grass = MakeLook({"blades", "leaf-litter"}, {100, 0.60, 0.42}, {48, 0.45, 0.62},
                                 {9, 0.12, 0.14}, 0.045, 1.5);
  ClassLookSpec grass_leaves = MakeLook({"leaf-litter", "blades"}, {30, 0.70, 0.50},
                                        {95, 0.50, 0.38}, {14, 0.15, 0.18}, 0.06, 2.0);
  ClassLookSpec pavement =
      MakeLook({"asphalt"}, {40, 0.06, 0.22}, {46, 0.55, 0.78}, {4, 0.03, 0.10}, 0.006, 3.0);
  ClassLookSpec veg_soft =
      MakeLook({"stems", "canes"}, {88, 0.55, 0.55}, {50, 0.45, 0.70}, {10, 0.12, 0.15}, 0.05);
  ClassLookSpec bramble =
      MakeLook({"canes", "stems"}, {345, 0.50, 0.36}, {80, 0.45, 0.40}, {12, 0.12, 0.12}, 0.08);
  ClassLookSpec bush =
      MakeLook({"foliage"}, {105, 0.60, 0.40}, {120, 0.55, 0.12}, {8, 0.10, 0.15}, 0.05);
  ClassLookSpec tree_big =
      MakeLook({"bark"}, {30, 0.22, 0.32}, {90, 0.20, 0.45}, {6, 0.06, 0.10}, 0.05);
  ClassLookSpec canopy =
      MakeLook({"foliage"}, {110, 0.55, 0.36}, {125, 0.50, 0.10}, {10, 0.10, 0.15}, 0.07);
  template <class V>
  void Visit(V& v) {
    v.Field("grass", grass, {"grass"});
    v.Field("grass-leaves", grass_leaves, {"dead leaves on grass"});
    v.Field("pavement", pavement, {"asphalt"});
    v.Field("vegSoft", veg_soft, {"soft vegetation stems"});
    v.Field("bramble", bramble, {"bramble canes"});
    v.Field("bush", bush, {"bush foliage (its woody core shows as the bush's shaded interior)"});
    v.Field("treeBig", tree_big, {"tree trunks"});
    v.Field("canopy", canopy, {"tree canopies"});
  }
};

/// A locale's appearance: the light of its day and the state of its vegetation and pavement.
/// Appearance varies far more between locales than proprioception does (DESIGN.md).
struct AppearanceSpec {
  double vegetation_hue_shift_deg = 0.0;
  double vegetation_saturation = 1.0;
  double dead_grass = 0.12;
  double leaf_density = 0.5;
  double pavement_age = 0.4;
  double hay_on_pavement = 0.0;
  double undergrowth_shade = 0.35;
  double exposure_ev = 0.0;
  int texture_px = 1024;
  SunSpec sun;
  SkySpec sky;
  ClassLooksSpec classes;
  template <class V>
  void Visit(V& v) {
    v.Field("vegetation_hue_shift_deg", vegetation_hue_shift_deg,
            {"hue shift of all live vegetation (+ = towards yellow, - = towards blue-green)", "deg",
             Between(-60, 60)});
    v.Field("vegetation_saturation", vegetation_saturation,
            {"saturation multiplier of all live vegetation", "", Between(0, 2)});
    v.Field("dead_grass", dead_grass,
            {"fraction of dead (straw-coloured) blades in grass and under the leaves", "",
             Between(0, 1)});
    v.Field("leaf_density", leaf_density,
            {"fraction of grass-leaves ground covered by leaves", "", Between(0, 1)});
    v.Field("pavement_age", pavement_age,
            {"0 = fresh black asphalt, 1 = old grey asphalt with cracks and patches", "",
             Between(0, 1)});
    v.Field("hay_on_pavement", hay_on_pavement,
            {"fraction of pavement covered by scattered hay (in drifts)", "", Between(0, 1)});
    v.Field("undergrowth_shade", undergrowth_shade,
            {"darkening of the ground inside stem thickets (litter and shade)", "", Between(0, 1)});
    v.Field("exposure_ev", exposure_ev,
            {"camera exposure relative to the reference", "EV", Between(-6, 6)});
    v.Field("texture_px", texture_px,
            {"side of each generated ground texture tile", "px", Between(64, 4096)});
    v.Field("sun", sun, {"the sun"});
    v.Field("sky", sky, {"the sky"});
    v.Field("classes", classes, {"per-class textures and colours"});
  }
};

/// The camera pair (thesis §3.3: two Pixim HDR colour cameras, 720 x 487, slightly cross-eyed,
/// about 72 deg horizontal field of view together with a few columns of overlap).
struct CameraSpec {
  bool enabled = true;
  int width_px = 720;
  int height_px = 487;
  double pixel_aspect = 0.909;
  double supersample = 1.0;
  double near_m = 0.05;
  double far_m = 300.0;
  bool shadows = true;
  int shadow_map_px = 2048;
  int anisotropy = 1;
  double lod_tolerance_px = 1.0;
  CameraUnitSpec left;
  CameraUnitSpec right = {
      "camera-right", 18.2, 10.0, 0.0, 35.5, {-1.7, 2.3}, {-0.16, 0.10, -0.0003, 0.0005, 0.0}};
  CameraSensorSpec sensor;
  AppearanceSpec appearance;
  CameraSpec() { left.principal_offset_px = {2.1, -1.4}; }
  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled, {"render the image pair and the painted masks at every stop"});
    v.Field("width_px", width_px, {"image width", "px", Between(16, 8192)});
    v.Field("height_px", height_px, {"image height", "px", Between(16, 8192)});
    v.Field("pixel_aspect", pixel_aspect,
            {"pixel width / height (D1 sampling of a 4:3 frame: 10/11); fy = pixel_aspect * fx", "",
             Between(0.5, 2)});
    v.Field("supersample", supersample,
            {"render resolution relative to the output before resampling (anti-aliasing of the "
             "colour image; masks are always point-sampled)",
             "", Between(1, 3)});
    v.Field("near_m", near_m,
            {"nearest rendered distance along the optical axis", "m", Range{0, 10, true, false}});
    v.Field("far_m", far_m, {"farthest rendered distance", "m", Between(1, 100000)});
    v.Field("shadows", shadows, {"cast sun shadows (one shadow map per locale)"});
    v.Field("shadow_map_px", shadow_map_px,
            {"shadow map side (2048 over a 35 m locale: 1.7 cm texels; larger maps cost llvmpipe "
             "cache misses)",
             "px", Between(256, 16384)});
    v.Field("anisotropy", anisotropy,
            {"anisotropic filtering of the ground textures (1 = trilinear only; llvmpipe is ~5x "
             "slower with 4)",
             "", Between(1, 16)});
    v.Field("lod_tolerance_px", lod_tolerance_px,
            {"largest image displacement a coarser level of detail of the ground or the stems may "
             "cause (its height or width error seen from the camera); 0 = always the full mesh",
             "px", Between(0, 5)});
    v.Field("left", left, {"the left camera (looks right)"});
    v.Field("right", right, {"the right camera (looks left)"});
    v.Field("sensor", sensor, {"exposure, noise and tone curve"});
    v.Field("appearance", appearance, {"the locale's appearance"});
    v.Require(far_m > near_m, "far_m", "must be > near_m");
    CheckOptics(v, "left", left);
    CheckOptics(v, "right", right);
  }

  /// Pinhole focal lengths of a camera, px.
  double Fx(const CameraUnitSpec& c) const {
    return width_px / 2.0 / std::tan(c.hfov_deg * 3.14159265358979323846 / 360.0);
  }
  double Fy(const CameraUnitSpec& c) const { return pixel_aspect * Fx(c); }

 private:
  // The radial distortion must not fold the image: r (1 + k1 r^2 + k2 r^4 + k3 r^6) has to grow
  // with r out to (beyond) the image corners.
  template <class V>
  void CheckOptics(V& v, const char* key, const CameraUnitSpec& c) {
    if (!(c.hfov_deg > 0 && c.hfov_deg < 170) || width_px < 1 || height_px < 1) return;
    const double fx = Fx(c), fy = Fy(c);
    const double xc = (width_px / 2.0 + std::abs(c.principal_offset_px[0])) / fx;
    const double yc = (height_px / 2.0 + std::abs(c.principal_offset_px[1])) / fy;
    const double corner = std::sqrt(xc * xc + yc * yc);
    const double k1 = c.distortion[0], k2 = c.distortion[1], k3 = c.distortion[4];
    double fold = -1;
    for (double r = 0; r <= 4 * corner; r += corner / 400) {
      const double r2 = r * r;
      if (r * (1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2) > 1.05 * corner) break;
      if (1 + 3 * k1 * r2 + 5 * k2 * r2 * r2 + 7 * k3 * r2 * r2 * r2 <= 0.05) {
        fold = r;
        break;
      }
    }
    const std::string k = std::string(key) + ".distortion";
    v.Require(fold < 0, k.c_str(),
              "the radial distortion folds the image: r (1 + k1 r^2 + k2 r^4 + k3 r^6) stops "
              "growing at r = " +
                  FormatNumber(std::round(fold * 1000) / 1000) + ", inside the image corner (r = " +
                  FormatNumber(std::round(corner * 1000) / 1000) + ")");
  }
};

/// Cross-checks of the camera pair against the vehicle (called from Scenario::Visit): each
/// camera's mount must exist (when the `cameras` section names it), lie outside the body box and
/// the bumper, and the camera must not look into the vehicle (more than 5 % of its image on the
/// body box, bumper or wheels). `Vehicle` is scenarios::VehicleSpec.
template <class V, class Vehicle>
void CheckCameraRig(V& v, const CameraSpec& cams, const Vehicle& veh) {
  if (!cams.enabled) return;
  using core::kDeg;
  const auto boxes = VehicleBodyBoxes(veh);
  const bool given = v.Given("cameras");
  const CameraUnitSpec* units[2] = {&cams.left, &cams.right};
  const char* names[2] = {"left", "right"};
  for (int c = 0; c < 2; ++c) {
    const CameraUnitSpec& u = *units[c];
    int mount = -1;
    for (size_t i = 0; i < veh.mounts.size(); ++i)
      if (veh.mounts[i].name == u.mount) mount = static_cast<int>(i);
    const std::string ckey = std::string("cameras.") + names[c];
    if (mount < 0) {
      std::string all;
      for (const auto& m : veh.mounts) all += (all.empty() ? "" : ", ") + m.name;
      if (given)
        v.Require(false, (ckey + ".mount").c_str(),
                  "unknown mount site '" + u.mount +
                      "' (vehicle.mounts: " + (all.empty() ? std::string("none") : all) + ")");
      continue;
    }
    const core::Vec3& p = veh.mounts[mount].pos_m;
    const std::string mkey = "vehicle.mounts[" + veh.mounts[mount].name + "].pos_m";
    bool in = false;
    for (const auto& b : boxes)
      if (b.box.Contains(p)) {
        v.Require(false, mkey.c_str(),
                  std::string("camera '") + names[c] + "' at mount '" + u.mount +
                      "' lies inside the vehicle's " + b.name);
        in = true;
        break;
      }
    if (in) continue;
    // Rays through a grid of pixels of the pinhole image, turned into V by Rx(roll), then
    // Ry(pitch), then Rz(yaw), one after the other.
    const core::Mat3 rx = core::Rx(u.roll_deg * kDeg), ry = core::Ry(u.pitch_deg * kDeg);
    const core::Mat3 rz = core::Rz(u.yaw_deg * kDeg);
    const double fx = cams.Fx(u), fy = cams.Fy(u);
    if (!(fx > 0) || !(fy > 0)) continue;
    int blocked = 0, total = 0;
    const char* what = "";
    for (int gy = 0; gy < 11; ++gy)
      for (int gx = 0; gx < 16; ++gx, ++total) {
        // Camera-frame direction (OpenCV), then V: R_0 maps (x, y, z)_C to (z, -x, -y)_V.
        const double xn = ((gx + 0.5) / 16 - 0.5) * cams.width_px / fx;
        const double yn = ((gy + 0.5) / 11 - 0.5) * cams.height_px / fy;
        const core::Vec3 d = core::Apply(rz, core::Apply(ry, core::Apply(rx, {1.0, -xn, -yn})));
        for (const auto& b : boxes)
          if (std::isfinite(core::RayBoxEntry(b.box, p, d))) {
            ++blocked;
            what = b.name;
            break;
          }
      }
    if (blocked * 20 > total) {
      v.Require(false, (given ? ckey : mkey).c_str(),
                std::string("camera '") + names[c] + "' looks into the vehicle: " +
                    std::to_string(100 * blocked / total) + " % of its view is on the " + what);
    }
  }
}

}  // namespace lagr::scenarios
