// Benchmark: Embree ray casting against MuJoCo's own mj_ray on the same scene, measured in one
// run, and the time of one stop's lidar scan. The scene is a thesis locale of at least 1 M
// triangles (sea2-11 by default): Embree casts its triangulation, mj_ray the same scene as
// MuJoCo primitives (height field, capsules, ellipsoids, cylinders). Both on 2 threads; the
// rays are a stop's lidar footprint rays in firing order, and a second, incoherent set.
//   lagrsim_bench_lidar [scenario.yaml]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"
#include "scenes/mesh.h"
#include "sensors/brute_caster.h"
#include "sensors/embree_caster.h"
#include "sensors/lidar.h"
#include "sim/mujoco_env.h"

namespace {

using namespace lagr;
using Clock = std::chrono::steady_clock;
constexpr int kThreads = 2;

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the whole process, s (all threads): on a shared machine the wall clock also
// counts other people's work.
double ProcessCpu() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Rays per CPU-second of `caster` on `rays` (one thread's throughput).
double CpuRate(const sensors::RayCaster& caster, const std::vector<sensors::Ray>& rays,
               double min_s) {
  std::vector<sensors::Hit> hits(rays.size());
  caster.Cast(rays, hits);
  size_t cast = 0;
  const double c0 = ProcessCpu();
  double s = 0;
  do {
    caster.Cast(rays, hits);
    cast += rays.size();
    s = ProcessCpu() - c0;
  } while (s < min_s);
  return cast / s;
}

// Throughput of a measurement: rays per wall-clock second, and rays per CPU-second of one
// thread times the threads (what the threads would do on idle cores; the machine may be shared).
struct Rate {
  double wall = 0, cpu = 0;
};

// `caster` on `rays`, repeated for at least `min_s`.
Rate EmbreeRate(const sensors::RayCaster& caster, const std::vector<sensors::Ray>& rays,
                std::vector<sensors::Hit>& hits, double min_s, int threads) {
  hits.resize(rays.size());
  caster.Cast(rays, hits);  // warm up
  size_t cast = 0;
  const auto t0 = Clock::now();
  const double c0 = ProcessCpu();
  double s = 0;
  do {
    caster.Cast(rays, hits);
    cast += rays.size();
    s = Seconds(t0);
  } while (s < min_s);
  return {cast / s, cast / ((ProcessCpu() - c0) / threads)};
}

// mj_ray on every `stride`-th ray, split over kThreads threads.
Rate MujocoRate(sim::MujocoEnv& env, const std::vector<sensors::Ray>& rays, size_t stride,
                std::vector<double>* dist, std::vector<size_t>* which) {
  which->clear();
  for (size_t i = 0; i < rays.size(); i += stride) which->push_back(i);
  const size_t n = which->size();
  std::vector<double> pnt(3 * n), vec(3 * n);
  for (size_t q = 0; q < n; ++q)
    for (int k = 0; k < 3; ++k)
      pnt[3 * q + k] = rays[(*which)[q]].org[k], vec[3 * q + k] = rays[(*which)[q]].dir[k];
  dist->assign(n, -1);
  std::vector<int> geom(n, -1);
  const auto t0 = Clock::now();
  const double c0 = ProcessCpu();
  core::ParallelFor(kThreads, kThreads, [&](int64_t w, int) {
    const size_t a = n * w / kThreads, b = n * (w + 1) / kThreads;
    env.RayCastMuJoCo(pnt.data() + 3 * a, vec.data() + 3 * a, b - a, dist->data() + a,
                      geom.data() + a);
  });
  return {n / Seconds(t0), n / ((ProcessCpu() - c0) / kThreads)};
}

double LoadAverage() {
  double l = -1;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  return l;
}

// Incoherent rays: random origins over the path, random directions below 20 deg up.
std::vector<sensors::Ray> RandomRays(const scenes::Scene& scene, size_t n) {
  std::vector<sensors::Ray> random_rays(n);
  core::Rng rng(1, "bench.lidar");
  for (auto& r : random_rays) {
    const double x = rng.Uniform(0, scene.path.region_front_x + 3), y = rng.Uniform(-4, 4);
    r.org = {float(x), float(y), float(scene.ground.Height(x, y) + rng.Uniform(0.5, 1.5))};
    const double az = rng.Uniform(0, 2 * 3.14159265358979), el = std::asin(rng.Uniform(-1, 0.35));
    r.dir = {float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)),
             float(std::sin(el))};
    r.tmax = 50;
  }
  return random_rays;
}

// Single-thread throughput per CPU-second of every option, to choose the defaults.
void PrintVariants(const scenes::Mesh& mesh, const std::string& device_config,
                   const std::vector<sensors::Ray>& lidar_rays,
                   const std::vector<sensors::Ray>& random_rays) {
  const char* api_names[] = {"packet16", "packet8", "single", "stream"};
  for (bool quads : {true, false})
    for (bool robust : {true, false})
      for (bool hq : {true, false}) {
        sensors::EmbreeCasterOptions o;
        o.threads = 1, o.robust = robust, o.high_quality = hq, o.quads = quads;
        o.device_config = device_config;
        for (int a = 0; a < 4; ++a) {
          o.api = static_cast<sensors::EmbreeApi>(a);
          const sensors::EmbreeCaster c(mesh, o);
          std::printf(
              "variant quads=%d robust=%d hq=%d %-8s: lidar %.2f M rays per CPU-s, incoherent "
              "%.2f\n",
              quads, robust, hq, api_names[a], CpuRate(c, lidar_rays, 1.0) / 1e6,
              CpuRate(c, random_rays, 1.0) / 1e6);
        }
      }
}

// How mj_ray's distances (`dist` of rays `which`) agree with Embree's hits.
struct Agreement {
  size_t sampled = 0, agree = 0;
  double median_mm = 0;  // median |distance difference| where both hit
};

Agreement Agree(const std::vector<sensors::Hit>& hits, const std::vector<sensors::Ray>& rays,
                const std::vector<double>& dist, const std::vector<size_t>& which) {
  Agreement a;
  std::vector<double> dd;
  for (size_t q = 0; q < which.size(); ++q) {
    const auto& h = hits[which[q]];
    const bool mj = dist[q] >= 0 && dist[q] <= rays[which[q]].tmax;
    a.agree += mj == h.hit();
    if (mj && h.hit()) dd.push_back(std::abs(dist[q] - h.t));
  }
  std::sort(dd.begin(), dd.end());
  a.sampled = which.size();
  a.median_mm = dd.empty() ? 0.0 : dd[dd.size() / 2] * 1e3;
  return a;
}

// mj_ray on the scene as MuJoCo primitives and as the same triangles Embree casts.
struct MujocoComparison {
  Rate lidar, random, tri;
  int primitives = 0;
  double load_s = 0, tri_load_s = 0;
  Agreement agreement, tri_agreement;
};

MujocoComparison CompareMujoco(const scenes::Scene& scene, const scenes::Mesh& mesh,
                               const std::vector<sensors::Ray>& lidar_rays,
                               const std::vector<sensors::Hit>& hits,
                               const std::vector<sensors::Ray>& random_rays) {
  MujocoComparison m;
  auto t0 = Clock::now();
  const sensors::MjcfModel model = sensors::SceneMjcf(scene);
  auto env = sim::MujocoEnv::FromXml(model.xml, model.assets);
  env->Forward();
  m.load_s = Seconds(t0);
  m.primitives = env->model()->ngeom - 1;
  std::vector<double> dist;
  std::vector<size_t> which;
  // About 3000 rays: mj_ray is slow.
  const size_t stride = std::max<size_t>(1, lidar_rays.size() / 3000);
  m.lidar = MujocoRate(*env, lidar_rays, stride, &dist, &which);
  m.agreement = Agree(hits, lidar_rays, dist, which);
  m.random =
      MujocoRate(*env, random_rays, std::max<size_t>(1, random_rays.size() / 3000), &dist, &which);
  // And the same triangles Embree casts, as MuJoCo mesh geoms (mj_ray tests every face).
  t0 = Clock::now();
  const sensors::MjcfModel tri_model = sensors::MeshMjcf(mesh);
  auto tri_env = sim::MujocoEnv::FromXml(tri_model.xml, tri_model.assets);
  tri_env->Forward();
  m.tri_load_s = Seconds(t0);
  m.tri = MujocoRate(*tri_env, lidar_rays, lidar_rays.size() / 60, &dist, &which);
  m.tri_agreement = Agree(hits, lidar_rays, dist, which);
  return m;
}

void PrintComparison(const Rate& embree_lidar, const Rate& embree_random, const MujocoComparison& m,
                     size_t triangles) {
  std::printf(
      "bench lidar: machine load average %.1f on %u cores; rates per wall-clock second, and in "
      "[] per CPU-second of each thread (the same threads on idle cores)\n",
      LoadAverage(), std::thread::hardware_concurrency());
  std::printf(
      "bench lidar: Embree %.1f [%.1f] M rays/s on %d threads on a stop's lidar rays in firing "
      "order (target >= 10 M/s); %.1f [%.1f] M rays/s on incoherent rays\n",
      embree_lidar.wall / 1e6, embree_lidar.cpu / 1e6, kThreads, embree_random.wall / 1e6,
      embree_random.cpu / 1e6);
  std::printf(
      "bench lidar: mj_ray on MuJoCo's own primitives for the scene (height field + %d "
      "capsules, ellipsoids, cylinders; loaded in %.1f s): %.0f [%.0f] rays/s on %d threads on "
      "the same rays, %.0f [%.0f] on the incoherent ones\n",
      m.primitives, m.load_s, m.lidar.wall, m.lidar.cpu, kThreads, m.random.wall, m.random.cpu);
  std::printf(
      "bench lidar: Embree / mj_ray on primitives = %.0fx [%.0fx] on lidar rays, %.0fx [%.0fx] "
      "on incoherent rays\n",
      embree_lidar.wall / m.lidar.wall, embree_lidar.cpu / m.lidar.cpu,
      embree_random.wall / m.random.wall, embree_random.cpu / m.random.cpu);
  const Agreement& ta = m.tri_agreement;
  std::printf(
      "bench lidar: mj_ray on the same %zu triangles as 2 mesh geoms (loaded in %.1f s): %.1f "
      "[%.1f] "
      "rays/s on %d threads; Embree / mj_ray = %.0fx [%.0fx] (target >= 1000x); %zu rays "
      "agree on hit/miss for %.1f %%, median |distance difference| %.3f mm\n",
      triangles, m.tri_load_s, m.tri.wall, m.tri.cpu, kThreads, embree_lidar.wall / m.tri.wall,
      embree_lidar.cpu / m.tri.cpu, ta.sampled, 100.0 * ta.agree / std::max<size_t>(1, ta.sampled),
      ta.median_mm);
  const Agreement& a = m.agreement;
  std::printf(
      "bench lidar: on %zu sampled lidar rays Embree (default 8-sided stems, 8 x 12 "
      "ellipsoids) and mj_ray agree on hit/miss for %.2f %%, median |distance difference| "
      "%.2f mm\n",
      a.sampled, 100.0 * a.agree / std::max<size_t>(1, a.sampled), a.median_mm);
}

// One stop's scan, end to end: median of 5.
void PrintStopScan(const scenarios::Scenario& sc, const sensors::WobblerLidar& lidar,
                   const sensors::RayCaster& caster, const sensors::Pose6& pose, size_t rays) {
  std::vector<double> times, cpus;
  size_t points = 0, beams = 0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
    const double c0 = ProcessCpu();
    const sensors::LidarCloud c = lidar.ScanStop(caster, pose, 30.0, rep);
    times.push_back(Seconds(t0));
    cpus.push_back(ProcessCpu() - c0);
    points = c.points.size(), beams = c.beams_fired;
  }
  std::sort(times.begin(), times.end());
  std::sort(cpus.begin(), cpus.end());
  std::printf(
      "bench lidar: one stop (%zu beams x %d footprint rays = %zu rays) scanned in %.0f ms "
      "(median of 5, %d caster threads; %.0f ms of CPU): %zu points; the 3 s window is %.0fx "
      "real time\n",
      beams, sc.lidar.scanner.beam_samples, rays, times[2] * 1e3, kThreads, cpus[2] * 1e3, points,
      sc.lidar.window_s / times[2]);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/sea2-11.yaml";
  const auto sc = scenarios::LoadScenario(file);
  auto t0 = Clock::now();
  const scenes::Scene scene = scenes::BuildScene(sc);
  const scenes::Mesh mesh = scenes::TriangulateScene(scene);
  const double mesh_s = Seconds(t0);
  sensors::EmbreeCasterOptions opt;
  opt.threads = kThreads;
  opt.device_config = "threads=" + std::to_string(kThreads);
  t0 = Clock::now();
  const sensors::EmbreeCaster caster(mesh, opt);
  const double bvh_s = Seconds(t0);
  std::printf("bench lidar: %s, %zu triangles (triangulated in %.2f s, Embree BVH in %.2f s)\n",
              sc.locale.id.c_str(), mesh.TriangleCount(), mesh_s, bvh_s);

  // A stop at the last waypoint, facing the above-ground class.
  const sensors::WobblerLidar lidar(sc.lidar, sc.vehicle, sc.seed);
  const double xw = scene.path.waypoints_x.back();
  const sensors::Pose6 pose{xw, 0, scene.ground.Height(xw, 0), 0, 0, 0};
  const auto pose_fn = [pose](double) { return pose; };
  const auto lidar_rays = lidar.StopRays(pose_fn, 30.0);
  const std::vector<sensors::Ray> random_rays = RandomRays(scene, lidar_rays.size());
  if (std::getenv("LAGR_BENCH_LIDAR_VARIANTS"))
    PrintVariants(mesh, opt.device_config, lidar_rays, random_rays);
  std::vector<sensors::Hit> hits, random_hits;
  const Rate embree_lidar = EmbreeRate(caster, lidar_rays, hits, 2.0, kThreads);
  const Rate embree_random = EmbreeRate(caster, random_rays, random_hits, 2.0, kThreads);
  const MujocoComparison mj = CompareMujoco(scene, mesh, lidar_rays, hits, random_rays);
  PrintComparison(embree_lidar, embree_random, mj, mesh.TriangleCount());
  PrintStopScan(sc, lidar, caster, pose, lidar_rays.size());
  return 0;
}
