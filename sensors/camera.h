#pragma once
// The Pixim camera pair (SPEC.md §5; thesis §3.3, §4.1, §6.1): headless OpenGL rendering
// (OSMesa, llvmpipe; sensors/gl_context.h) of the scene's triangulation (scenes/mesh.h, the same
// mesh the lidar casts rays against) with the locale's procedural textures and light
// (scenes/appearance.h), and the "painted" class masks rendered from the same geometry through
// the same camera model.
//
// Image formation, in order (an ideal pinhole render, then separate composable stages):
//  1. pinhole render of linear radiance and of the class of every pixel, slightly wider and
//     taller than the output so that the lens distortion can be applied by resampling;
//  2. lens distortion (OpenCV model k1, k2, p1, p2, k3): each output pixel's normalised
//     coordinates are undistorted (Newton, |error| < 1e-12) and the render is sampled there:
//     bilinear for the image, nearest for the mask (never blended);
//  3. exposure (2^exposure_ev) and vignetting; 4. sensor noise (read + shot, seeded);
//  5. the Pixim's logarithmic HDR tone curve and 8-bit quantisation.
// Masks use ClassColorBgr (scenes/scene.h); pixels without a class (sky, the distant backdrop
// beyond the modelled terrain) are kNoClassBgr (black).
//
// Frames: W the locale frame, V the vehicle frame (scenarios/scenario.h), C the camera frame in
// OpenCV convention (x right, y down, z forward); pixel (0, 0) is the centre of the top-left
// pixel. A point X_V of the vehicle frame is at X_C = R_CV X_V + t_CV in the camera frame.
//
// Determinism: the same scenario, scene, mesh, pose and stop index give byte-identical images,
// in any process, for any LP_NUM_THREADS (llvmpipe's rasteriser threads) and in a fresh context.
#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "scenarios/scenario.h"
#include "scenes/mesh.h"
#include "scenes/scene.h"
#include "sensors/gl_context.h"
#include "sim/timeline.h"
#include "triallog/calibration.h"

namespace lagr::sensors {

using Vec3 = std::array<double, 3>;

/// Mask colour (BGR) of pixels that show no class: sky and the backdrop beyond the terrain.
inline constexpr std::array<uint8_t, 3> kNoClassBgr = {0, 0, 0};
/// Class index of such pixels in CameraFrame::class_index.
inline constexpr uint8_t kNoClassIndex = 255;

/// Pose of the vehicle frame V in W: position (m) and R_WV = Rz(yaw) Ry(pitch) Rx(roll) (rad),
/// as in sim::StateSample.
using VehiclePose = core::Pose6;
VehiclePose PoseOf(const sim::StateSample& s);

/// Intrinsic and extrinsic calibration of one camera in OpenCV convention: the TrialLog's type,
/// written to and read from trial.yaml by triallog/calibration.h.
using triallog::CameraCalibration;

/// Both cameras' calibrations (left, right) from vehicle.mounts and scenario.cameras. Throws
/// std::invalid_argument when a camera's mount site does not exist.
std::vector<CameraCalibration> MakeCalibration(const scenarios::Scenario& sc);

/// One camera's products at a stop.
struct CameraFrame {
  cv::Mat image;        ///< CV_8UC3 BGR, the camera's image
  cv::Mat mask;         ///< CV_8UC3 BGR, ClassColorBgr per pixel, kNoClassBgr where no class
  cv::Mat class_index;  ///< CV_8U, TerrainClass per pixel, kNoClassIndex where no class
};

/// Both cameras' products at a stop.
struct StopImages {
  CameraFrame left, right;
};

/// Work done by the last render (for benchmarks).
struct RenderStats {
  int render_width = 0, render_height = 0;  ///< size of the pinhole render, px
  int chunks_drawn = 0, chunks_total = 0;
  int64_t triangles_drawn = 0;
};

/// The camera pair of a locale. The constructor uploads the mesh (static buffers), the
/// locale's textures and the sun's shadow map once; RenderStop() then renders any number of
/// stops. Thread-safe: renders are serialised on the rig's own GL context.
class CameraRig {
 public:
  /// Throws GlError when OpenGL fails (no context, a shader that does not compile, an
  /// incomplete framebuffer, ...) and std::invalid_argument for an empty mesh or a missing
  /// mount site. `mesh` must triangulate `scene`; it is not kept.
  CameraRig(const scenarios::Scenario& sc, const scenes::Scene& scene, const scenes::Mesh& mesh,
            const GlContextOptions& gl = {});
  ~CameraRig();
  CameraRig(const CameraRig&) = delete;
  CameraRig& operator=(const CameraRig&) = delete;

  /// Renders the image pair and masks of the vehicle at `pose`. The sensor noise is seeded by
  /// (scenario seed, "sensors.camera.noise", 2 * stop_index + camera). Throws GlError.
  StopImages RenderStop(const VehiclePose& pose, int stop_index);
  /// One camera (0 = left, 1 = right) with noise stream index `noise_index`.
  CameraFrame Render(int camera, const VehiclePose& pose, uint64_t noise_index);

  const std::vector<CameraCalibration>& calibration() const;
  RenderStats last_stats() const;
  /// Chunk frustum culling and levels of detail on (default) or off: the benchmark's reference,
  /// every triangle of the full mesh (the same images up to the LOD tolerance).
  void set_culling_and_lod(bool on);
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lagr::sensors
