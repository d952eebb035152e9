#include "pipeline/assemble.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <thread>

#include "core/format.h"
#include "pipeline/extero.h"
#include "pipeline/proprio_sinks.h"
#include "scenes/top_view.h"
#include "sensors/proprio_synth.h"
#include "triallog/writer.h"

namespace lagr::pipeline {
namespace {

using scenarios::ClassName;

std::string ClassStr(uint8_t c) {
  return c == sim::kNoClass ? "" : std::string(ClassName(static_cast<scenarios::TerrainClass>(c)));
}

// Every `decim`-th timeline sample: the rate of the CSV files.
size_t Decimation(const scenarios::Scenario& sc, const sim::Timeline& tl) {
  return std::max<size_t>(
      1, static_cast<size_t>(std::lround(1.0 / (sc.physics.timeline_rate_hz * tl.dt))));
}

// trial.yaml's header, stops and moving intervals.
triallog::TrialLog Header(const scenarios::Scenario& sc, const sim::Timeline& tl) {
  auto sample_at = [&](double t) -> const sim::StateSample& {
    const size_t i =
        std::min(tl.samples.size() - 1, static_cast<size_t>(std::max(0.0, std::round(t / tl.dt))));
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
    l.stops.push_back(
        {static_cast<int>(i), s.waypoint, s.t_start, s.t_end, mid.est_x, mid.est_y, mid.est_yaw});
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
    o += core::Fixed(s.t, 3) + "," + core::Fixed(s.x, 5) + "," + core::Fixed(s.y, 5) + "," +
         core::Fixed(s.z, 5) + "," + core::Fixed(s.roll, 6) + "," + core::Fixed(s.pitch, 6) + "," +
         core::Fixed(s.yaw, 6) + "," + core::Fixed(s.v_forward, 4) + "\n";
  }
  w.WriteFile("truth/pose.csv", o);
  o = "t,phase,waypoint,v_forward,yaw_rate,omega_left,omega_right,torque_left,torque_right,"
      "susp_left,susp_right,class_wheel_left,class_wheel_right,class_caster_left,"
      "class_caster_right,normal_wheel_left,normal_wheel_right,normal_caster_left,"
      "normal_caster_right,slip_left,slip_right,bumper_force,veg_force_x,veg_class,"
      "stems_bent,stems_scraping,stems_entangled\n";
  for (size_t i = 0; i < tl.samples.size(); i += decim) {
    const auto& s = tl.samples[i];
    o += core::Fixed(s.t, 3) + "," + sim::PhaseName(s.phase) + "," +
         std::to_string(int(s.waypoint)) + "," + core::Fixed(s.v_forward, 4) + "," +
         core::Fixed(s.yaw_rate, 5) + "," + core::Fixed(s.wheel_omega[0], 4) + "," +
         core::Fixed(s.wheel_omega[1], 4) + "," + core::Fixed(s.torque[0], 3) + "," +
         core::Fixed(s.torque[1], 3) + "," + core::Fixed(s.suspension[0], 5) + "," +
         core::Fixed(s.suspension[1], 5);
    // Appended piece by piece: GCC 12 misreports "," + std::string with -Wrestrict.
    for (const auto& c : s.contact) (o += ',') += ClassStr(c.cls);
    for (const auto& c : s.contact) (o += ',') += core::Fixed(c.normal_n, 2);
    (o += ',') += core::Fixed(s.contact[0].slip_mps, 4) + "," +
                  core::Fixed(s.contact[1].slip_mps, 4) + "," + core::Fixed(s.bumper_force_n, 2) +
                  "," + core::Fixed(s.veg_force[0], 2) + "," + ClassStr(s.veg_class) + "," +
                  std::to_string(s.stems_bent) + "," + std::to_string(s.stems_scraping) + "," +
                  std::to_string(s.stems_entangled) + "\n";
  }
  w.WriteFile("truth/state.csv", o);
}

// truth/events.csv, objects.csv, scenario.yaml and scene_map.png.
void WriteTruthWorld(const TrialProducts& p, triallog::TrialLogWriter& w) {
  const auto& tl = *p.timeline;
  const auto& scene = *p.scene;
  std::string o = "t,kind,detail,x,y,z,value\n";
  for (const auto& e : tl.events)
    o += core::Fixed(e.t, 4) + "," + e.kind + "," + e.detail + "," + core::Fixed(e.x, 4) + "," +
         core::Fixed(e.y, 4) + "," + core::Fixed(e.z, 4) + "," + core::Fixed(e.value, 3) + "\n";
  w.WriteFile("truth/events.csv", o);
  o = "kind,class,x,y,z,radius,height,tip_x,tip_y,tip_z\n";
  for (const auto& t : scene.trees)
    o += std::string("trunk,treeBig,") + core::Fixed(t.base[0], 4) + "," +
         core::Fixed(t.base[1], 4) + "," + core::Fixed(t.base[2], 4) + "," +
         core::Fixed(t.trunk_radius, 4) + "," + core::Fixed(t.trunk_height, 4) + ",,,\n";
  for (const auto& b : scene.bushes)
    o += std::string("bush,bush,") + core::Fixed(b.base[0], 4) + "," + core::Fixed(b.base[1], 4) +
         "," + core::Fixed(b.base[2], 4) + "," + core::Fixed(b.radius, 4) + "," +
         core::Fixed(b.height, 4) + ",,,\n";
  for (const auto& s : scene.stems)
    o += std::string("stem,") + std::string(ClassName(s.cls)) + "," + core::Fixed(s.base[0], 4) +
         "," + core::Fixed(s.base[1], 4) + "," + core::Fixed(s.base[2], 4) + "," +
         core::Fixed(s.radius, 4) + ",," + core::Fixed(s.tip[0], 4) + "," +
         core::Fixed(s.tip[1], 4) + "," + core::Fixed(s.tip[2], 4) + "\n";
  w.WriteFile("truth/objects.csv", o);
  w.WriteFile("truth/scenario.yaml",
              "# the effective scenario of this trial, every default included\n" +
                  scenarios::ScenarioToYaml(*p.scenario) + "\n");
  scenes::TopViewTrack truth{{}, cv::Scalar(0, 0, 0)}, est{{}, cv::Scalar(0, 0, 255)};
  for (size_t i = 0; i < tl.samples.size(); i += 50) {
    truth.points.push_back({tl.samples[i].x, tl.samples[i].y});
    est.points.push_back({tl.samples[i].est_x, tl.samples[i].est_y});
  }
  triallog::WritePng(w.Path("truth/scene_map.png"), scenes::DrawTopView(scene, 20, {truth, est}));
}

// The proprioceptive synthesis and the exteroceptive stops, overlapped (p.overlap: the synthesis
// on this thread while the extero thread writes the stops and then `truth_files`) or one after
// the other (the caller then writes the truth files).
struct SensorOutputs {
  sensors::ProprioResult signals;
  ExteroResult extero;
};

SensorOutputs RunSensors(const TrialProducts& p, triallog::TrialLogWriter& w,
                         core::StageProfile& prof, const std::function<void()>& truth_files) {
  const bool proprio = p.suite && !p.suite->sensors.empty();
  const std::string within = p.overlap ? kOverlapStage : "";
  SensorOutputs out;
  std::atomic<bool> abort{false};
  auto synthesize = [&] {
    const std::string stage = "proprio synthesis";
    out.signals = prof.Time(
        stage,
        [&] {
          return sensors::SynthesizeProprio(*p.scenario, *p.suite, *p.timeline,
                                            WavSinks(w, &prof, p.overlap ? within : stage, &abort),
                                            p.threads, p.progress);
        },
        within);
  };
  ExteroOptions eo;
  eo.threads = p.threads, eo.profile = &prof, eo.within = within, eo.pipelined = p.overlap;
  if (!p.overlap) {
    if (proprio) synthesize();
    out.extero = WriteExteroceptive(*p.scenario, *p.scene, *p.timeline, w, eo);
    return out;
  }
  prof.Time(within, [&] {
    std::unique_ptr<ExteroThread> own;
    ExteroThread* extero = p.extero;
    if (!extero) extero = (own = std::make_unique<ExteroThread>(*p.scenario, *p.scene, eo)).get();
    extero->Start(
        *p.timeline, w, [&] { prof.Time("pose, labels, truth", truth_files, within); }, &abort);
    try {
      if (proprio) synthesize();
    } catch (...) {
      // The extero thread writes into `w`: it must be done before `w` goes. When it failed
      // first (and so stopped the synthesis), its error is the one to report.
      const bool extero_failed = abort.load();
      extero->Cancel();
      try {
        extero->Wait();
      } catch (...) {
        if (extero_failed) throw;
      }
      throw;
    }
    out.extero = extero->Wait();
  });
  return out;
}

}  // namespace

void WriteTrialLog(const TrialProducts& p, const std::string& dir, bool overwrite) {
  const auto& sc = *p.scenario;
  const auto& tl = *p.timeline;
  core::StageProfile scratch;
  core::StageProfile& prof = p.profile ? *p.profile : scratch;
  triallog::TrialLogWriter w(dir, overwrite);
  const bool proprio = p.suite && !p.suite->sensors.empty();
  const auto truth_files = [&] {
    WritePoseAndLabels(p, w);
    WriteTruthTimeline(p, w);
    WriteTruthWorld(p, w);
  };
  const SensorOutputs s = RunSensors(p, w, prof, truth_files);
  const auto t_meta = std::chrono::steady_clock::now();

  triallog::TrialYaml y;
  y.log = Header(sc, tl);
  y.log.extero = s.extero.stops;
  if (proprio) y.sensors = Sensors(sc, *p.suite, s.signals);
  y.cameras = s.extero.calibration;
  y.lidar = s.extero.lidar_extrinsics;
  y.simulator_truth = true;
  w.WriteTrialYaml(y);
  if (proprio) WriteClocks(*p.suite, w);
  if (!p.overlap) truth_files();
  prof.Add(p.overlap ? "trial.yaml, clocks" : "trial.yaml, pose, labels, truth",
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t_meta).count());
  prof.Time("commit (rename into place)", [&] { w.Commit(); });
}

}  // namespace lagr::pipeline
