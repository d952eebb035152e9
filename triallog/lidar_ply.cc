#include "triallog/lidar_ply.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <type_traits>

#include "core/atomic_file.h"
#include "core/format.h"

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;

// Little-endian bytes of a value, whatever the host.
template <class T>
void Put(std::string& out, T v) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string Fixed(double v) { return core::Fixed(v, 6); }

std::string CommonComments(const LidarCloud& c) {
  return "comment stop " + std::to_string(c.stop) + " window " + Fixed(c.t_start) + " " +
         Fixed(c.t_end) + " s, scans " + std::to_string(c.first_scan) + ".." +
         std::to_string(c.first_scan + c.scans) + " (exclusive), beams fired " +
         std::to_string(c.beams_fired) + "\n";
}

}  // namespace

void WriteLidarPly(const std::string& path, const LidarCloud& c) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\n"
      "comment lagrsim lidar cloud, format version " +
      std::to_string(kLidarPlyVersion) +
      "\n"
      "comment frame V at the stop: x forward, y left, z up, origin at the front axle centre on "
      "the ground; x y z range in m\n"
      "comment t: fire time, robot clock, s; roll pitch: wobbler angles, rad; beam: beam angle, "
      "rad, 0 forward, + left\n"
      "comment intensity: reflectivity * cos(incidence) * spot fraction; return: 1 first, 2 last "
      "echo; returns: echoes of the beam in this file\n" +
      CommonComments(c) + "element vertex " + std::to_string(c.points.size()) + "\n" +
      "property float x\nproperty float y\nproperty float z\nproperty double t\n"
      "property float range\nproperty float intensity\nproperty uchar return\n"
      "property uchar returns\nproperty float roll\nproperty float pitch\nproperty float beam\n"
      "property uint scan\nproperty ushort beam_index\nend_header\n";
  out.reserve(out.size() + c.points.size() * 43);
  for (const auto& p : c.points) {
    Put(out, p.x), Put(out, p.y), Put(out, p.z);
    Put(out, p.t);
    Put(out, p.range), Put(out, p.intensity);
    Put(out, p.ret), Put(out, p.returns);
    Put(out, p.roll), Put(out, p.pitch), Put(out, p.beam);
    Put(out, p.scan), Put(out, p.beam_index);
  }
  core::WriteFileAtomic(path, out);
}

void WriteLidarTruthPly(const std::string& path, const LidarCloud& c) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\n"
      "comment lagrsim lidar truth, format version " +
      std::to_string(kLidarPlyVersion) + ": one vertex per point of lidar/" +
      StopCloudFileName(c.stop) +
      ", same order\n"
      "comment class: 0 grass, 1 grass-leaves, 2 pavement, 3 vegSoft, 4 bramble, 5 bush, 6 "
      "treeBig; part: 0 ground, 1 stem, 2 bushFoliage, 3 bushCore, 4 trunk, 5 canopy\n"
      "comment object: stem, bush or tree index (ground: grid cell); true_*: noise-free range (m) "
      "and point in the locale frame W (m)\n" +
      CommonComments(c) + "element vertex " + std::to_string(c.points.size()) + "\n" +
      "property uchar class\nproperty uchar part\nproperty uint object\nproperty float true_range\n"
      "property float true_x\nproperty float true_y\nproperty float true_z\nend_header\n";
  out.reserve(out.size() + c.points.size() * 22);
  for (const auto& p : c.points) {
    Put(out, p.cls), Put(out, p.part), Put(out, p.object);
    Put(out, p.true_range), Put(out, p.true_w[0]), Put(out, p.true_w[1]), Put(out, p.true_w[2]);
  }
  core::WriteFileAtomic(path, out);
}

void WriteStopCloud(const std::string& log_dir, const LidarCloud& c) {
  const fs::path dir(log_dir);
  WriteLidarPly((dir / "lidar" / StopCloudFileName(c.stop)).string(), c);
  WriteLidarTruthPly((dir / "truth" / "lidar" / StopCloudFileName(c.stop)).string(), c);
}

}  // namespace lagr::triallog
