#pragma once
// Parameters of the proprioceptive signal models (DESIGN.md "Modelling the signals",
// shared/SIGNALS.md). Defaults are this testbed's documented choices; sources are named in the
// field docs. Forces in N, accelerations in g, pressures in Pa (at 1 m from the source).
#include <array>
#include <string>
#include <type_traits>

#include "scenarios/config_io.h"

namespace lagr::scenarios {

/// Fine texture a tyre rolls over (what MuJoCo's 5 cm height field cannot hold).
struct TextureSpec {
  double force_n = 4.0;
  double corner_cycles_per_m = 150.0;
  double cushion_hz = 0;
  double event_rate_per_m = 0;
  double event_force_n = 0;
  std::array<double, 2> event_hz = {800, 5000};
  double event_decay_s = 0.004;
  double joint_spacing_m = 0;
  double joint_force_n = 0;
  double air_pa = 0.02;
  double patchiness_db = 4.0;
  double patch_length_m = 0.6;
  /// Keys of the older language that made surfaces exist only in the signals: the reader
  /// reports each with where its replacement lives in the scene; writers and schema never see
  /// them.
  template <class V>
  static void RejectRemoved(V& v) {
    if constexpr (std::is_same_v<V, core::YamlReader>) {
      static constexpr const char* kIncl =
          "use locale.inclusions (ground-class patches in the scene that every sensor sees)";
      static constexpr const char* kBrush =
          "use locale.brush (short stems in the scene that every sensor sees)";
      static constexpr std::array<std::array<const char*, 2>, 8> kRemoved = {
          {{"inclusion_class", kIncl},
           {"inclusion_fraction", kIncl},
           {"inclusion_length_m", kIncl},
           {"brush_force_n", kBrush},
           {"brush_air_pa", kBrush},
           {"brush_fraction", kBrush},
           {"brush_woody", kBrush},
           {"brush_snap_per_m", kBrush}}};
      for (const auto& [key, use] : kRemoved) {
        std::string ignored;
        v.Field(key, ignored);
        v.Require(!v.Given(key), key, std::string("removed: ") + use);
      }
    }
  }
  template <class V>
  void Visit(V& v) {
    RejectRemoved(v);
    v.Field("patchiness_db", patchiness_db,
            {"rms variation of the texture level along the track (worn and rough patches, tufts, "
             "leaf piles)",
             "dB", Between(0, 30)});
    v.Field("patch_length_m", patch_length_m,
            {"correlation length of that variation", "m", Positive()});
    v.Field("force_n", force_n,
            {"rms tyre force of the rolling texture at 0.5 m/s", "N", NonNegative()});
    v.Field("corner_cycles_per_m", corner_cycles_per_m,
            {"spatial corner of the texture spectrum (ISO 13473 macro texture 0.5-50 mm); above it "
             "the force spectrum falls as n^-2",
             "1/m", Positive()});
    v.Field("cushion_hz", cushion_hz,
            {"compliant ground (grass) damps the texture force above this frequency; 0 = rigid",
             "Hz", NonNegative()});
    v.Field("event_rate_per_m", event_rate_per_m,
            {"texture events (leaf crackle, grit) per metre rolled by each wheel", "1/m",
             NonNegative()});
    v.Field("event_force_n", event_force_n,
            {"median peak force of a texture event", "N", NonNegative()});
    v.Field("event_hz", event_hz,
            {"[min, max] ring frequency of texture events (PhISEM crunch ~800 Hz, sticks ~5.5 kHz)",
             "Hz", Positive()});
    v.Field("event_decay_s", event_decay_s,
            {"decay time constant of a texture event", "s", Positive()});
    v.Field("joint_spacing_m", joint_spacing_m,
            {"mean spacing of pavement joints and cracks; 0 = none", "m", NonNegative()});
    v.Field("joint_force_n", joint_force_n,
            {"peak force when a wheel crosses a joint", "N", NonNegative()});
    v.Field("air_pa", air_pa,
            {"rolling sound at 1 m per N of texture force", "Pa/N", NonNegative()});
  }
};

/// The defaults of one ground class's texture.
inline TextureSpec MakeTexture(double force_n, double corner, double cushion_hz, double event_rate,
                               double event_force, std::array<double, 2> event_hz,
                               double event_decay_s, double joint_spacing_m, double joint_force_n,
                               double air_pa, double patchiness_db, double patch_length_m) {
  TextureSpec t;
  t.force_n = force_n, t.corner_cycles_per_m = corner, t.cushion_hz = cushion_hz;
  t.event_rate_per_m = event_rate, t.event_force_n = event_force, t.event_hz = event_hz;
  t.event_decay_s = event_decay_s, t.joint_spacing_m = joint_spacing_m,
  t.joint_force_n = joint_force_n;
  t.air_pa = air_pa, t.patchiness_db = patchiness_db, t.patch_length_m = patch_length_m;
  return t;
}

/// Contact sound and vibration of an above-ground class at the bumper.
struct VegetationSoundSpec {
  double scrape_force_n = 0;
  std::array<double, 2> scrape_hz = {800, 6000};
  double scrape_air_pa = 0;
  double contact_force_n = 0;
  double snap_force_n = 0;
  double snap_air_pa = 0;
  double twig_rate_per_n_s = 0;
  double leafy_stems = 0;
  template <class V>
  void Visit(V& v) {
    v.Field(
        "leafy_stems", leafy_stems,
        {"stems in contact at which half of the scrape is woody: the first, sparse contact is the "
         "outer leafy shoots and rustles in the vegSoft band; 0 = always woody",
         "", NonNegative()});
    v.Field("scrape_force_n", scrape_force_n,
            {"rms bumper force of stems scraping, per stem in contact, at 0.5 m/s", "N",
             NonNegative()});
    v.Field("scrape_hz", scrape_hz,
            {"[low, high] band of scrape and rustle noise", "Hz", Positive()});
    v.Field("scrape_air_pa", scrape_air_pa,
            {"rustle/scrape sound at 1 m per stem in contact at 0.5 m/s", "Pa", NonNegative()});
    v.Field("contact_force_n", contact_force_n,
            {"peak force of a stem first touching the bumper", "N", NonNegative()});
    v.Field("snap_force_n", snap_force_n,
            {"peak force of a stem snapping or slipping off", "N", NonNegative()});
    v.Field("snap_air_pa", snap_air_pa, {"peak snap sound at 1 m", "Pa", NonNegative()});
    v.Field("twig_rate_per_n_s", twig_rate_per_n_s,
            {"twig cracks per second per N/s of compression-force rise (bushes)", "1/N",
             NonNegative()});
  }
};

/// Structural paths from the contacts to the mount structures.
struct StructureSpec {
  double unsprung_mass_kg = 5.5;
  double bumper_mass_kg = 20.0;
  double chassis_mass_kg = 58.0;
  double isolation_db = -32.0;
  double cross_db = -26.0;
  double bumper_mode_hz = 170.0;
  double mode_spacing_hz = 55.0;
  int modes = 8;
  double loss_factor = 0.02;
  double mast_mode_hz = 14.0;
  double mast_loss_factor = 0.05;
  double chassis_ref_distance_m = 0.35;
  double impact_mass_kg = 20.0;
  double impact_contact_s = 0.004;
  double impact_air_pa_per_n = 0.005;
  template <class V>
  void Visit(V& v) {
    v.Field("impact_mass_kg", impact_mass_kg,
            {"mass brought to rest in the first, short impact of the bumper on a trunk (the bumper "
             "and its mounts; the rest of the vehicle follows in MuJoCo's slower contact)",
             "kg", Positive()});
    v.Field("impact_contact_s", impact_contact_s,
            {"duration of that impact, a half-sine of peak pi J / (2 T) for impulse J = mass x "
             "closing speed (rubber-faced bumper on bark: a guess)",
             "s", Between(0.0002, 0.05)});
    v.Field(
        "impact_air_pa_per_n", impact_air_pa_per_n,
        {"knock of the impact in the air at 1 m per N of peak force (the mallet's 2 Pa per 400 N)",
         "Pa/N", NonNegative()});
    v.Field("chassis_ref_distance_m", chassis_ref_distance_m,
            {"distance from an axle's attachment at which isolation_db holds; farther, the bending "
             "waves spread in the chassis plate and fall as r^-1/2 (Cremer, Heckl & Petersson)",
             "m", Between(0.01, 5)});
    v.Field(
        "unsprung_mass_kg", unsprung_mass_kg,
        {"axle + wheel mass feeling the tyre force directly (SIGNALS.md §2)", "kg", Positive()});
    v.Field("bumper_mass_kg", bumper_mass_kg,
            {"effective mass of the bumper for contact forces", "kg", Positive()});
    v.Field("chassis_mass_kg", chassis_mass_kg,
            {"mass of the chassis for forces reaching it", "kg", Positive()});
    v.Field("isolation_db", isolation_db,
            {"structure-borne gain from the axle into the chassis above the suspension's body mode",
             "dB", Between(-80, 0)});
    v.Field("cross_db", cross_db,
            {"structure-borne gain from the bumper back to the axle", "dB", Between(-80, 0)});
    v.Field(
        "bumper_mode_hz", bumper_mode_hz,
        {"first bending mode of the bumper panel (0.6 x 0.15 m steel ~170 Hz)", "Hz", Positive()});
    v.Field("mode_spacing_hz", mode_spacing_hz,
            {"spacing of the higher bumper/chassis panel modes", "Hz", Positive()});
    v.Field("modes", modes, {"number of panel modes modelled", "", Between(1, 40)});
    v.Field("loss_factor", loss_factor,
            {"panel loss factor eta (bolted steel 0.01-0.05)", "", Between(0.001, 0.5)});
    v.Field("mast_mode_hz", mast_mode_hz,
            {"first bending mode of the sensor mast", "Hz", Positive()});
    v.Field("mast_loss_factor", mast_loss_factor,
            {"loss factor of the mast mode", "", Between(0.001, 0.5)});
  }
};

/// Drivetrain lines tied to the wheel speed.
struct DrivetrainSpec {
  double gear_ratio = 32.0;
  int gear_teeth = 17;
  double mesh_force_n = 0.6;
  double mesh_force_per_nm = 0.15;
  double motor_air_pa = 0.004;
  double brush_noise_pa = 0.03;
  std::array<double, 2> brush_noise_hz = {1500, 8000};
  template <class V>
  void Visit(V& v) {
    v.Field("brush_noise_pa", brush_noise_pa,
            {"broadband commutator-brush and bearing noise of each motor at 1 m at 0.5 m/s (rises "
             "with speed and torque)",
             "Pa", NonNegative()});
    v.Field("brush_noise_hz", brush_noise_hz, {"[low, high] band of that noise", "Hz", Positive()});
    v.Field("gear_ratio", gear_ratio, {"motor revolutions per wheel revolution", "", Positive()});
    v.Field("gear_teeth", gear_teeth,
            {"teeth of the motor pinion (gear mesh = teeth x motor rate)", "", Between(1, 200)});
    v.Field("mesh_force_n", mesh_force_n,
            {"gear-mesh force amplitude at no load", "N", NonNegative()});
    v.Field("mesh_force_per_nm", mesh_force_per_nm,
            {"added mesh force per N m of wheel torque", "N/(N m)", NonNegative()});
    v.Field("motor_air_pa", motor_air_pa,
            {"motor and gear whine at 1 m per N of mesh force", "Pa/N", NonNegative()});
  }
};

/// Air: propagation and background sound.
struct AirSpec {
  double speed_of_sound_mps = 343.0;
  double ambient_pa = 0.003;
  double wind_mps = 2.0;
  double wind_screen_db = 0.0;
  double ground_reflection_grass = 0.55;
  double ground_reflection_pavement = 0.95;
  double wind_ref_height_m = 2.0;
  double roughness_length_m = 0.05;
  double gust_db = 6.0;
  double gust_s = 2.0;
  double screen_diameter_m = 0.05;
  double rolling_radiator_m = 0.2;
  template <class V>
  void Visit(V& v) {
    v.Field("screen_diameter_m", screen_diameter_m,
            {"diameter D of the microphones' wind screens: Strasberg's third-octave wind noise "
             "L = 40 log V - 23 log(f D / V) + 15 dB holds for 0.1 < f D / V < 5",
             "m", Between(0.005, 0.5)});
    v.Field(
        "rolling_radiator_m", rolling_radiator_m,
        {"size (radius) of the tyre and wheel radiating the rolling sound: below c / (2 pi a) "
         "a compact vibrating body radiates 6 dB/octave less (small-radiator efficiency); 0 = flat",
         "m", Between(0, 2)});
    v.Field("wind_ref_height_m", wind_ref_height_m,
            {"height at which wind_mps holds; below it the wind follows the log profile", "m",
             Positive()});
    v.Field("roughness_length_m", roughness_length_m,
            {"aerodynamic roughness length of the ground (mown grass 0.01, long grass 0.05, shrubs "
             "0.2)",
             "m", Between(0.001, 1)});
    v.Field("gust_db", gust_db,
            {"rms variation of the wind-noise level (gusts)", "dB", Between(0, 30)});
    v.Field("gust_s", gust_s, {"correlation time of the gusts", "s", Positive()});
    v.Field("speed_of_sound_mps", speed_of_sound_mps, {"speed of sound", "m/s", Between(300, 400)});
    v.Field("ambient_pa", ambient_pa, {"rms diffuse ambient sound (pink)", "Pa", NonNegative()});
    v.Field("wind_mps", wind_mps, {"mean wind speed at the microphones", "m/s", NonNegative()});
    v.Field("wind_screen_db", wind_screen_db,
            {"wind-noise reduction beyond the foam screen of diameter screen_diameter_m that "
             "Strasberg's fit already includes (0 for these mics' plain screens)",
             "dB", Between(-60, 0)});
    v.Field("ground_reflection_grass", ground_reflection_grass,
            {"reflection coefficient of soft ground (grass, leaves) for the image source", "",
             Between(0, 1)});
    v.Field("ground_reflection_pavement", ground_reflection_pavement,
            {"reflection coefficient of pavement", "", Between(0, 1)});
  }
};

/// The whole proprioceptive model.
struct ProprioSpec {
  double master_rate_hz = 51200;
  double block_s = 0.1;
  TextureSpec grass =
      MakeTexture(3.0, 120.0, 350.0, 4.0, 1.5, {300, 1500}, 0.006, 0, 0, 0.015, 4.0, 0.5);
  TextureSpec grass_leaves =
      MakeTexture(3.2, 120.0, 450.0, 70.0, 2.5, {800, 5500}, 0.003, 0, 0, 0.03, 5.0, 0.6);
  TextureSpec pavement =
      MakeTexture(2.5, 400.0, 0.0, 25.0, 1.2, {1500, 7000}, 0.0015, 1.6, 60.0, 0.02, 5.0, 1.0);
  VegetationSoundSpec veg_soft{1.0, {1500, 8000}, 0.004, 1.0, 0.0, 0.0, 0.0};
  VegetationSoundSpec bramble{6.0, {700, 6000}, 0.01, 10.0, 60.0, 0.15, 0.0, 3.0};
  VegetationSoundSpec bush{3.0, {500, 4000}, 0.006, 6.0, 40.0, 0.08, 0.02};
  StructureSpec structure;
  DrivetrainSpec drivetrain;
  AirSpec air;
  template <class V>
  void Visit(V& v) {
    v.Field("master_rate_hz", master_rate_hz,
            {"rate at which sources and paths are synthesised (>= every board's rate)", "Hz",
             Between(8000, 400000)});
    v.Field("block_s", block_s, {"streaming block length", "s", Between(0.01, 2)});
    v.Field("grass", grass, {"rolling texture of grass"});
    v.Field("grass-leaves", grass_leaves, {"rolling texture of dead leaves on grass (crackle)"});
    v.Field("pavement", pavement, {"rolling texture of pavement (grit, joints)"});
    v.Field("vegSoft", veg_soft, {"soft vegetation at the bumper"});
    v.Field("bramble", bramble, {"bramble at the bumper"});
    v.Field("bush", bush, {"bush at the bumper"});
    v.Field("structure", structure, {"structural paths"});
    v.Field("drivetrain", drivetrain, {"motor and gear lines"});
    v.Field("air", air, {"air propagation and background sound"});
  }
  const TextureSpec& Texture(int ground_class) const {
    return ground_class == 1 ? grass_leaves : ground_class == 2 ? pavement : grass;
  }
};

}  // namespace lagr::scenarios
