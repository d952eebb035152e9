#include "triallog/camera_io.h"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace lagr::triallog {
namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& msg) {
  throw TrialLogError(file + ": error: " + msg);
}

// The file of `camera`'s image (or mask) at `stop`, checked to be named by the log.
std::string StopFile(const TrialLog& log, int stop, const std::string& camera, bool mask) {
  const ExteroStop& e = FindExteroStop(log, stop);
  const std::string* rel = nullptr;
  if (camera == "left") rel = mask ? &e.left_label : &e.left;
  if (camera == "right") rel = mask ? &e.right_label : &e.right;
  const std::string yaml = (std::filesystem::path(log.dir) / "trial.yaml").string();
  if (rel == nullptr) Fail(yaml, "no camera \"" + camera + "\" (known: left, right)");
  if (rel->empty()) {
    Fail(yaml, "extero: stop " + std::to_string(stop) + " has no " + camera +
                   (mask ? " class mask" : " image") + " (a log without cameras?)");
  }
  return (std::filesystem::path(log.dir) / *rel).string();
}

cv::Mat ReadPng(const std::string& path) {
  if (!std::filesystem::exists(path)) Fail(path, "no such file");
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) Fail(path, "not a readable image");
  if (m.type() != CV_8UC3) Fail(path, "not an 8-bit 3-channel (BGR) image");
  return m;
}

}  // namespace

const ExteroStop& FindExteroStop(const TrialLog& log, int stop) {
  for (const ExteroStop& e : log.extero) {
    if (e.stop == stop) return e;
  }
  const std::string yaml = (std::filesystem::path(log.dir) / "trial.yaml").string();
  Fail(yaml, "extero: no stop " + std::to_string(stop) + " (the log has " +
                 std::to_string(log.extero.size()) + " exteroceptive stops)");
}

cv::Mat ReadStopImage(const TrialLog& log, int stop, const std::string& camera) {
  return ReadPng(StopFile(log, stop, camera, false));
}

cv::Mat ReadStopClassMask(const TrialLog& log, int stop, const std::string& camera) {
  const std::string path = StopFile(log, stop, camera, true);
  const cv::Mat bgr = ReadPng(path);
  const cv::Mat image = ReadStopImage(log, stop, camera);
  if (bgr.size() != image.size()) {
    Fail(path, "mask is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                   " px but the image is " + std::to_string(image.cols) + "x" +
                   std::to_string(image.rows));
  }
  cv::Mat out(bgr.size(), CV_8UC1);
  for (int v = 0; v < bgr.rows; ++v) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(v);
    uint8_t* o = out.ptr<uint8_t>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const std::array<uint8_t, 3> c = {in[u][0], in[u][1], in[u][2]};
      if (c == kNoClassBgr) {
        o[u] = kNoClassIndex;
        continue;
      }
      const std::optional<TerrainClass> cls = ClassOfColorBgr(c);
      if (!cls) {
        Fail(path, "pixel (" + std::to_string(u) + ", " + std::to_string(v) +
                       "): colour (B, G, R) = (" + std::to_string(c[0]) + ", " +
                       std::to_string(c[1]) + ", " + std::to_string(c[2]) + ") is no class colour");
      }
      o[u] = static_cast<uint8_t>(static_cast<int>(*cls));
    }
  }
  return out;
}

}  // namespace lagr::triallog
