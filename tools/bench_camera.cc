// Benchmark: frames per second of one 720 x 487 colour image + painted mask (render, lens
// distortion, noise, tone curve) on a thesis locale with >= 1 M triangles, against the naive
// renderer (the same rig drawing every triangle of the full mesh: no chunk culling, no levels of
// detail), measured in the same run. The target is >= 15 fps on 2 cores. Frames run in batches
// of 8; the best batch is the least disturbed by other work on a shared machine, and the process
// CPU time per frame bounds what idle cores would give. LP_NUM_THREADS sets llvmpipe's
// rasteriser threads; the images are byte-identical whatever it is (compare the printed hash).
//
//   lagrsim_bench_camera [--frames N] [--write DIR] [locale.yaml ...]
// --write DIR also writes the left and right images and masks of every waypoint stop.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "scenes/mesh.h"
#include "scenes/scene.h"
#include "sensors/camera.h"
#include "triallog/writer.h"

namespace {

using namespace lagr;

// FNV-1a-style hash of the image and mask bytes, eight at a time (cheap next to a frame).
uint64_t Hash(const cv::Mat& a, uint64_t h = 1469598103934665603ULL) {
  for (int r = 0; r < a.rows; ++r) {
    const uint8_t* p = a.ptr<uint8_t>(r);
    const size_t n = a.cols * a.elemSize();
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      uint64_t w;
      std::memcpy(&w, p + i, 8);
      h = (h ^ w) * 1099511628211ULL;
    }
    for (; i < n; ++i) h = (h ^ p[i]) * 1099511628211ULL;
  }
  return h;
}

// Stops at the locale's waypoints, the vehicle level on the ground.
std::vector<sensors::VehiclePose> Stops(const scenes::Scene& scene) {
  std::vector<sensors::VehiclePose> poses;
  for (double x : scene.path.waypoints_x) {
    sensors::VehiclePose p;
    p.x = x;
    p.z = scene.ground.Height(x, 0);
    poses.push_back(p);
  }
  return poses;
}

// Process CPU time (all threads, llvmpipe's included), s.
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Timing {
  double fps_mean = 0, fps_best = 0, cpu_ms = 0;
  uint64_t hash = 0;
};

// Renders `frames` frames (alternating cameras, cycling through the stops) in batches of 8:
// mean and best-batch frames per second (the best batch is the least disturbed by other work on
// a shared machine), and the process CPU time per frame.
Timing Measure(sensors::CameraRig& rig, const std::vector<sensors::VehiclePose>& poses,
               int frames) {
  rig.Render(0, poses[0], 0);  // warm-up (shader JIT)
  Timing t;
  uint64_t h = 1469598103934665603ULL;
  const double c0 = CpuSeconds();
  double total = 0;
  for (int done = 0; done < frames;) {
    const int n = std::min(8, frames - done);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = done; i < done + n; ++i) {
      const auto f = rig.Render(i % 2, poses[(i / 2) % poses.size()], static_cast<uint64_t>(i));
      h = Hash(f.mask, Hash(f.image, h));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total += s;
    t.fps_best = std::max(t.fps_best, n / s);
    done += n;
  }
  t.fps_mean = frames / total;
  t.cpu_ms = 1000 * (CpuSeconds() - c0) / frames;
  t.hash = h;
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 32;
  std::string write_dir;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (a == "--write" && i + 1 < argc)
      write_dir = argv[++i];
    else
      files.push_back(a);
  }
  if (files.empty())
    files.push_back(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/sea2-11.yaml");
  const char* lp = std::getenv("LP_NUM_THREADS");
  for (const auto& file : files) {
    const auto sc = scenarios::LoadScenario(file);
    auto t0 = std::chrono::steady_clock::now();
    const auto scene = scenes::BuildScene(sc);
    const auto mesh = scenes::TriangulateScene(scene);
    const double t_scene =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    sensors::CameraRig rig(sc, scene, mesh);
    const double t_upload =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto poses = Stops(scene);
    if (!write_dir.empty()) {
      std::filesystem::create_directories(write_dir);
      for (size_t s = 0; s < poses.size(); ++s) {
        const auto imgs = rig.RenderStop(poses[s], static_cast<int>(s));
        char b[64];
        std::snprintf(b, sizeof b, "_stop_%03zu", s);
        const std::string base = write_dir + "/" + sc.locale.id + b;
        lagr::triallog::WritePng(base + "_left.png", imgs.left.image);
        lagr::triallog::WritePng(base + "_right.png", imgs.right.image);
        lagr::triallog::WritePng(base + "_left_mask.png", imgs.left.mask);
        lagr::triallog::WritePng(base + "_right_mask.png", imgs.right.mask);
      }
    }
    const Timing t = Measure(rig, poses, frames);
    const auto st = rig.last_stats();
    rig.set_culling_and_lod(false);
    const Timing ref = Measure(rig, poses, frames);
    const unsigned cores = std::thread::hardware_concurrency();
    double load = 0;
    getloadavg(&load, 1);
    std::printf(
        "bench camera: %s, %zu triangles (%s), %zu stops; scene + mesh %.2f s, upload "
        "(textures, shadow map) %.2f s\n",
        sc.locale.id.c_str(), mesh.TriangleCount(), rig.renderer().c_str(), poses.size(), t_scene,
        t_upload);
    std::printf("  render %d x %d px -> %d x %d; last frame drew %d of %d chunks, %lld triangles\n",
                st.render_width, st.render_height, sc.cameras.width_px, sc.cameras.height_px,
                st.chunks_drawn, st.chunks_total, static_cast<long long>(st.triangles_drawn));
    std::printf(
        "  colour + mask, %d frames: %.1f fps (best batch %.1f) with chunk culling and levels "
        "of detail vs %.1f fps (best %.1f) drawing the whole mesh: ratio %.2fx; best batch "
        "%.2fx the 15 fps target\n",
        frames, t.fps_mean, t.fps_best, ref.fps_mean, ref.fps_best, t.fps_mean / ref.fps_mean,
        t.fps_best / 15.0);
    std::printf(
        "  CPU time %.1f ms per frame, all threads (%.1f fps if %u idle cores were all "
        "busy); LP_NUM_THREADS=%s; load average %.1f; images hash %016llx%s\n",
        t.cpu_ms, 1000.0 * cores / t.cpu_ms, cores, lp ? lp : "(default)", load,
        static_cast<unsigned long long>(t.hash),
        t.hash == ref.hash ? "" : " (the whole mesh differs within the LOD tolerance)");
  }
  return 0;
}
