#pragma once
// The one lidar point type of a TrialLog: what the lidar model produces (sensors/lidar.h), what
// the writer stores (triallog/lidar_ply.h) and what the reader returns (triallog/lidar_io.h).
// Files: lidar/stop_NNN.ply holds the measured fields, truth/lidar/stop_NNN.ply (simulation
// only, for evaluation) the truth fields of the same points in the same order.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lagr::triallog {

/// One return of one beam.
struct LidarPoint {
  float x = 0, y = 0,
        z = 0;          ///< the measured point in V at the stop (noisy range, ideal angles), m
  double t = 0;         ///< fire time on the robot clock, s
  float range = 0;      ///< measured range from the scan head, m (optional in a file: 0)
  float intensity = 0;  ///< echo power * range^2: reflectivity * cos(incidence) *
                        ///< spot fraction, summed over the echo (1 = a white
                        ///< Lambertian target filling the spot at normal incidence)
  float roll = 0, pitch = 0;  ///< mechanism angles at the fire time, rad
  float beam = 0;             ///< beam angle in the scan plane, rad (0 forward, + left)
  uint32_t scan = 0;          ///< global scan index (starts at scan / scan_rate_hz; optional)
  uint16_t beam_index = 0;    ///< 0 .. beams - 1, in firing order (optional)
  uint8_t ret = 1;            ///< 1 = first echo, 2 = last echo
  uint8_t returns = 1;        ///< returns reported for this beam (1 or 2; optional: 0)
  // Truth (simulation only: truth/lidar/).
  uint8_t cls = 0;       ///< TerrainClass (0-6) that gave most of the echo's power
  uint8_t part = 0;      ///< scenes::Part: 0 ground, 1 stem, 2 bushFoliage, 3 bushCore, 4 trunk,
                         ///< 5 canopy
  uint32_t object = 0;   ///< its index in truth/objects.csv order (ground: cell)
  float true_range = 0;  ///< noise-free echo range, m
  std::array<float, 3> true_w{0, 0, 0};  ///< noise-free point on the beam axis in W, m
};

/// The points of one stop: every return of every beam of the scans that start within the
/// window, in firing order (scan, beam, return).
struct LidarCloud {
  int stop = -1;                  ///< stop index
  double t_center = 0;            ///< midpoint of the window, s
  double t_start = 0, t_end = 0;  ///< the window [t_start, t_end), s
  uint32_t first_scan = 0;        ///< first scan index
  uint32_t scans = 0;             ///< scans fired
  uint64_t beams_fired = 0;       ///< scans * beams
  std::vector<LidarPoint> points;
};

/// "stop_007.ply" for stop 7 (three digits at least).
std::string StopCloudFileName(int stop);

}  // namespace lagr::triallog
