#pragma once
// Reader of a TrialLog's lidar clouds (docs/triallog.md): lidar/stop_NNN.ply, the points the
// robot measured at a stop, and (simulation only, for evaluation) truth/lidar/stop_NNN.ply, the
// true class of each of them. Binary little-endian PLY, one vertex per point. Like trial_log.h it
// depends on nothing of the simulator (DESIGN.md boundary 1): its own parser. The writer is
// triallog/lidar_ply.h.
//
// lidar/stop_NNN.ply properties (by name, in any order; the types are fixed):
//   required  float x, y, z (vehicle frame V at the stop, m), double t (robot clock, s),
//             float intensity, uchar return (1 first, 2 last echo), float roll, pitch
//             (mechanism angles, rad), float beam (beam angle, rad)
//   optional  float range (m), uchar returns, uint scan, ushort beam_index
// truth/lidar/stop_NNN.ply properties: uchar class, uchar part, uint object, float true_range,
//   true_x, true_y, true_z (locale frame W, m), all required.
// Any other property, another element, a text or big-endian format, a truncated or over-long
// body, a non-finite value, a return other than 1 or 2 or a class above 6 is an error.
#include <cstdint>
#include <string>
#include <vector>

#include "triallog/lidar_cloud.h"
#include "triallog/trial_log.h"

namespace lagr::triallog {

/// Reads a lidar/stop_NNN.ply: the measured fields of each point (optional ones the file lacks
/// read as 0; the truth fields stay 0). Throws TrialLogError "file:line: error: ..." (the header
/// line) or "file: error: ..." (the body) for anything the format does not allow.
std::vector<LidarPoint> ReadLidarPly(const std::string& path);

/// Reads a truth/lidar/stop_NNN.ply into the truth fields of `points`, the cloud it belongs to,
/// with the same checks. Throws TrialLogError when the file does not hold one vertex per point.
void ReadLidarTruthPly(const std::string& path, std::vector<LidarPoint>* points);

/// Stop `stop` of the TrialLog in `dir`: its cloud and, when `with_truth`, the truth of its
/// points. The window fields of the returned cloud are not in the files (trial.yaml's
/// `extero:` lists them) and stay at their defaults; `stop` is set.
LidarCloud ReadStopCloud(const std::string& dir, int stop, bool with_truth);

/// "<dir>/lidar/stop_NNN.ply" and "<dir>/truth/lidar/stop_NNN.ply" for stop `stop` of the
/// TrialLog in `dir` (three digits at least).
std::string LidarPlyPath(const std::string& dir, int stop);
std::string LidarTruthPlyPath(const std::string& dir, int stop);

}  // namespace lagr::triallog
