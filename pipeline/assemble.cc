#include "pipeline/assemble.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pipeline/extero.h"
#include "pipeline/proprio_sinks.h"
#include "scenes/top_view.h"
#include "sensors/proprio_synth.h"
#include "triallog/writer.h"

namespace lagr::pipeline {
namespace {

using scenarios::ClassName;

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

std::string ClassStr(uint8_t c) {
  return c == sim::kNoClass ? ""
                            : std::string(ClassName(static_cast<scenarios::TerrainClass>(c)));
}

// Every `decim`-th timeline sample: the rate of the CSV files.
size_t Decimation(const scenarios::Scenario& sc, const sim::Timeline& tl) {
  return std::max<size_t>(
      1, static_cast<size_t>(std::lround(1.0 / (sc.physics.timeline_rate_hz * tl.dt))));
}

// trial.yaml's header, stops and moving intervals.
triallog::TrialLog Header(const scenarios::Scenario& sc, const sim::Timeline& tl) {
  auto sample_at = [&](double t) -> const sim::StateSample& {
    const size_t i = std::min(tl.samples.size() - 1,
                              static_cast<size_t>(std::max(0.0, std::round(t / tl.dt))));
    return tl.samples[i];
  };
  triallog::TrialLog l;
  l.locale_id = sc.locale.id;
  l.locale_role = sc.locale.role;
  l.scenario = sc.name;
  l.seed = sc.seed;
  l.wheel_track_m = sc.vehicle.wheel_track_m;
  l.wheel_radius_m = sc.vehicle.wheel_radius_m;
  l.bumper_front_x_m = sc.vehicle.bumper_front_x_m;
  l.speed_mps = sc.trial.speed_mps;
  l.waypoint_spacing_m = sc.trial.waypoint_spacing_m;
  l.stop_duration_s = sc.trial.stop_duration_s;
  l.final_drive_m = sc.trial.final_drive_m;
  l.duration_s = tl.samples.empty() ? 0.0 : tl.samples.back().t + tl.dt;
  l.end_reason = tl.end_reason;
  l.t_rest_s = tl.t_rest;
  for (size_t i = 0; i < tl.stops.size(); ++i) {
    const auto& s = tl.stops[i];
    const auto& mid = sample_at(0.5 * (s.t_start + s.t_end));
    l.stops.push_back({static_cast<int>(i), s.waypoint, s.t_start, s.t_end, mid.est_x, mid.est_y,
                       mid.est_yaw});
  }
  for (const auto& m : tl.moves)
    l.moves.push_back({m.index, m.to_waypoint, m.t_start, m.t_end, m.t_cv_start, m.t_cv_end});
  return l;
}

// trial.yaml's `sensors:` list: the effective values of each sensor of the suite.
std::vector<triallog::SensorInfo> Sensors(const scenarios::Scenario& sc,
                                          const scenarios::SuiteSpec& suite,
                                          const sensors::ProprioResult& proprio) {
  std::vector<triallog::SensorInfo> out;
  for (size_t i = 0; i < suite.sensors.size(); ++i) {
    const auto& s = suite.sensors[i];
    const auto& t = suite.Type(s.type);
    const auto& b = suite.Board(s.board);
    triallog::SensorInfo o;
    o.name = s.name, o.type = s.type, o.medium = t.medium, o.unit = t.unit;
    o.range = s.range > 0 ? s.range : t.range;
    o.gain = s.gain > 0 ? s.gain : t.gain;
    o.mount = s.mount;
    for (const auto& m : sc.vehicle.mounts)
      if (m.name == s.mount) o.mount_pos_m = {m.pos_m[0], m.pos_m[1], m.pos_m[2]};
    const double n =
        std::sqrt(s.axis[0] * s.axis[0] + s.axis[1] * s.axis[1] + s.axis[2] * s.axis[2]);
    o.axis = {s.axis[0] / n, s.axis[1] / n, s.axis[2] / n};
    o.bandwidth_hz = s.bandwidth_hz > 0 ? s.bandwidth_hz : t.bandwidth_hz;
    o.board = b.name;
    o.rate_hz = b.rate_hz;
    o.samples = static_cast<uint64_t>(proprio.signals[i].samples);
    o.clipped = static_cast<uint64_t>(proprio.signals[i].clipped);
    o.file = "proprio/" + s.name + ".wav";
    out.push_back(std::move(o));
  }
  return out;
}

void WriteClocks(const scenarios::SuiteSpec& suite, triallog::TrialLogWriter& w) {
  std::vector<triallog::BoardInfo> known;
  std::vector<triallog::BoardClock> truth;
  std::string robot_clock_board;
  for (const auto& b : suite.boards) {
    triallog::BoardInfo k;
    k.name = b.name, k.rate_hz = b.rate_hz, k.bits = b.bits;
    for (const auto& s : suite.sensors)
      if (s.board == b.name) k.signals.push_back(s.name);
    known.push_back(std::move(k));
    truth.push_back({b.name, b.clock_offset_s, b.clock_drift_ppm});
    // The first board on the robot's own clock, if any.
    if (robot_clock_board.empty() && b.clock_offset_s == 0 && b.clock_drift_ppm == 0)
      robot_clock_board = b.name;
  }
  w.WriteClocks(known, robot_clock_board, &truth);
}

void WritePoseAndLabels(const TrialProducts& p, triallog::TrialLogWriter& w) {
  const auto& tl = *p.timeline;
  const size_t decim = Decimation(*p.scenario, tl);
  std::vector<triallog::PoseSample> pose;
  for (size_t i = 0; i < tl.samples.size(); i += decim) {
    const auto& s = tl.samples[i];
    pose.push_back({s.t, s.est_x, s.est_y, s.est_yaw, s.est_speed});
  }
  w.WritePose(pose);
  std::vector<triallog::TimeLabel> labels;
  for (const auto& l : *p.labels) labels.push_back({l.t_start, l.t_end, l.cls});
  w.WriteLabels(labels);
}

// truth/pose.csv and truth/state.csv: the simulator's state at the CSV rate.
void WriteTruthTimeline(const TrialProducts& p, triallog::TrialLogWriter& w) {
  const auto& tl = *p.timeline;
  const size_t decim = Decimation(*p.scenario, tl);
  std::string o = "t,x,y,z,roll,pitch,yaw,v_forward\n";
  for (size_t i = 0; i < tl.samples.size(); i += decim) {
    const auto& s = tl.samples[i];
    o += Fmt("%.3f", s.t) + "," + Fmt("%.5f", s.x) + "," + Fmt("%.5f", s.y) + "," +
         Fmt("%.5f", s.z) + "," + Fmt("%.6f", s.roll) + "," + Fmt("%.6f", s.pitch) + "," +
         Fmt("%.6f", s.yaw) + "," + Fmt("%.4f", s.v_forward) + "\n";
  }
  w.WriteFile("truth/pose.csv", o);
  o = "t,phase,waypoint,v_forward,yaw_rate,omega_left,omega_right,torque_left,torque_right,"
      "susp_left,susp_right,class_wheel_left,class_wheel_right,class_caster_left,"
      "class_caster_right,normal_wheel_left,normal_wheel_right,normal_caster_left,"
      "normal_caster_right,slip_left,slip_right,bumper_force,veg_force_x,veg_class,"
      "stems_bent,stems_scraping,stems_entangled\n";
  for (size_t i = 0; i < tl.samples.size(); i += decim) {
    const auto& s = tl.samples[i];
    o += Fmt("%.3f", s.t) + "," + sim::PhaseName(s.phase) + "," + std::to_string(int(s.waypoint)) +
         "," + Fmt("%.4f", s.v_forward) + "," + Fmt("%.5f", s.yaw_rate) + "," +
         Fmt("%.4f", s.wheel_omega[0]) + "," + Fmt("%.4f", s.wheel_omega[1]) + "," +
         Fmt("%.3f", s.torque[0]) + "," + Fmt("%.3f", s.torque[1]) + "," +
         Fmt("%.5f", s.suspension[0]) + "," + Fmt("%.5f", s.suspension[1]);
    // Appended piece by piece: GCC 12 misreports "," + std::string with -Wrestrict.
    for (const auto& c : s.contact) (o += ',') += ClassStr(c.cls);
    for (const auto& c : s.contact) (o += ',') += Fmt("%.2f", c.normal_n);
    (o += ',') += Fmt("%.4f", s.contact[0].slip_mps) + "," + Fmt("%.4f", s.contact[1].slip_mps) +
         "," + Fmt("%.2f", s.bumper_force_n) + "," + Fmt("%.2f", s.veg_force[0]) + "," +
         ClassStr(s.veg_class) + "," + std::to_string(s.stems_bent) + "," +
         std::to_string(s.stems_scraping) + "," + std::to_string(s.stems_entangled) + "\n";
  }
  w.WriteFile("truth/state.csv", o);
}

// truth/events.csv, objects.csv, scenario.yaml and scene_map.png.
void WriteTruthWorld(const TrialProducts& p, triallog::TrialLogWriter& w) {
  const auto& tl = *p.timeline;
  const auto& scene = *p.scene;
  std::string o = "t,kind,detail,x,y,z,value\n";
  for (const auto& e : tl.events)
    o += Fmt("%.4f", e.t) + "," + e.kind + "," + e.detail + "," + Fmt("%.4f", e.x) + "," +
         Fmt("%.4f", e.y) + "," + Fmt("%.4f", e.z) + "," + Fmt("%.3f", e.value) + "\n";
  w.WriteFile("truth/events.csv", o);
  o = "kind,class,x,y,z,radius,height,tip_x,tip_y,tip_z\n";
  for (const auto& t : scene.trees)
    o += std::string("trunk,treeBig,") + Fmt("%.4f", t.base[0]) + "," + Fmt("%.4f", t.base[1]) + "," +
         Fmt("%.4f", t.base[2]) + "," + Fmt("%.4f", t.trunk_radius) + "," +
         Fmt("%.4f", t.trunk_height) + ",,,\n";
  for (const auto& b : scene.bushes)
    o += std::string("bush,bush,") + Fmt("%.4f", b.base[0]) + "," + Fmt("%.4f", b.base[1]) + "," +
         Fmt("%.4f", b.base[2]) + "," + Fmt("%.4f", b.radius) + "," + Fmt("%.4f", b.height) +
         ",,,\n";
  for (const auto& s : scene.stems)
    o += std::string("stem,") + std::string(ClassName(s.cls)) + "," + Fmt("%.4f", s.base[0]) + "," +
         Fmt("%.4f", s.base[1]) + "," + Fmt("%.4f", s.base[2]) + "," + Fmt("%.4f", s.radius) +
         ",," + Fmt("%.4f", s.tip[0]) + "," + Fmt("%.4f", s.tip[1]) + "," +
         Fmt("%.4f", s.tip[2]) + "\n";
  w.WriteFile("truth/objects.csv", o);
  w.WriteFile("truth/scenario.yaml", "# the effective scenario of this trial, every default included\n" +
                                         scenarios::ScenarioToYaml(*p.scenario) + "\n");
  scenes::TopViewTrack truth{{}, cv::Scalar(0, 0, 0)}, est{{}, cv::Scalar(0, 0, 255)};
  for (size_t i = 0; i < tl.samples.size(); i += 50) {
    truth.points.push_back({tl.samples[i].x, tl.samples[i].y});
    est.points.push_back({tl.samples[i].est_x, tl.samples[i].est_y});
  }
  triallog::WritePng(w.Path("truth/scene_map.png"), scenes::DrawTopView(scene, 20, {truth, est}));
}

}  // namespace

void WriteTrialLog(const TrialProducts& p, const std::string& dir, bool overwrite) {
  const auto& sc = *p.scenario;
  const auto& tl = *p.timeline;
  triallog::TrialLogWriter w(dir, overwrite);
  const bool proprio = p.suite && !p.suite->sensors.empty();
  sensors::ProprioResult signals;
  if (proprio)
    signals = sensors::SynthesizeProprio(sc, *p.suite, tl, WavSinks(w), p.threads, p.progress);
  const ExteroResult extero = WriteExteroceptive(sc, *p.scene, tl, w, p.threads);

  triallog::TrialYaml y;
  y.log = Header(sc, tl);
  y.log.extero = extero.stops;
  if (proprio) y.sensors = Sensors(sc, *p.suite, signals);
  y.cameras = extero.calibration;
  y.lidar = extero.lidar_extrinsics;
  y.simulator_truth = true;
  w.WriteTrialYaml(y);
  if (proprio) WriteClocks(*p.suite, w);
  WritePoseAndLabels(p, w);
  WriteTruthTimeline(p, w);
  WriteTruthWorld(p, w);
  w.Commit();
}

}  // namespace lagr::pipeline
