#pragma once
// Files of a stop's lidar cloud in a TrialLog (docs/triallog.md): lidar/stop_NNN.ply, what the
// robot measured, and truth/lidar/stop_NNN.ply, the true class of each of those points. Both
// are binary little-endian PLY with one vertex per point, in the same order (firing order:
// scan, beam, return). The reader is triallog/lidar_io.h.
//
// lidar/stop_NNN.ply, per vertex:
//   float x, y, z       the point in the vehicle frame V at the stop (x forward, y left, z up,
//                       origin at the centre of the front axle on the ground), m; placed from
//                       the measured range and the calibrated mechanism model
//   double t            fire time on the robot clock, s
//   float range         measured range from the scan head, m
//   float intensity     reflectivity * cos(incidence) * fraction of the spot, summed over the
//                       echo (1 = a white Lambertian target filling the spot, normal incidence)
//   uchar return        1 = first echo of its beam, 2 = last echo
//   uchar returns       echoes of this beam in the file (1 or 2)
//   float roll, pitch   wobbler mechanism angles at the fire time, rad
//   float beam          beam angle in the scan plane, rad (0 = the scan head's forward, + left)
//   uint scan           scan index (the scan started at scan / scan_rate_hz)
//   ushort beam_index   beam index within the scan (firing order)
// truth/lidar/stop_NNN.ply, per vertex:
//   uchar class         TerrainClass (0 grass, 1 grass-leaves, 2 pavement, 3 vegSoft, 4 bramble,
//                       5 bush, 6 treeBig) of the surface that gave most of the echo's power
//   uchar part          scenes::Part (0 ground, 1 stem, 2 bushFoliage, 3 bushCore, 4 trunk,
//                       5 canopy)
//   uint object         index of that object in truth/objects.csv order (scenes::Mesh
//                       tri_object: a stem, bush or tree index; for the ground, the grid cell)
//   float true_range    noise-free echo range, m
//   float true_x, true_y, true_z   the noise-free point on the beam axis in the locale frame W, m
// Both headers carry comments (format version, frames, the stop and its window); the same cloud
// gives byte-identical files.
#include <string>

#include "triallog/lidar_cloud.h"

namespace lagr::triallog {

inline constexpr int kLidarPlyVersion = 1;

/// Writes the measured points of `cloud` to `path` atomically (core/atomic_file.h). Throws
/// core::IoError naming the path on any I/O failure (nothing is left at `path` then).
void WriteLidarPly(const std::string& path, const LidarCloud& cloud);
/// Writes the truth of `cloud`'s points to `path`, the same way.
void WriteLidarTruthPly(const std::string& path, const LidarCloud& cloud);
/// Both, as <log_dir>/lidar/stop_NNN.ply and <log_dir>/truth/lidar/stop_NNN.ply (folders
/// created as needed).
void WriteStopCloud(const std::string& log_dir, const LidarCloud& cloud);

}  // namespace lagr::triallog
