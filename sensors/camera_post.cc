#include <cmath>
#include <stdexcept>
#include <string>

#include "sensors/camera_impl.h"

// The camera's image formation after the pinhole render (sensors/camera.h, stages 2-5): the
// resampling maps of the lens distortion and vignetting, built once per camera, then per frame
// resampling, exposure, sensor noise and the HDR tone curve with 8-bit quantisation.

namespace lagr::sensors {
namespace {

// Counter-based noise: SplitMix64 finaliser.
inline uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
// 65536 standard normal deviates, the quantiles of evenly spaced probabilities (by bisection
// on erfc): a 16-bit random index draws from N(0, 1) in one table read. Deterministic and
// platform-independent (no library distribution).
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (int i = 0; i < 65536; ++i) {
      const double p = (i + 0.5) / 65536.0;
      double lo = -9, hi = 9;
      for (int it = 0; it < 60; ++it) {
        const double mid = (lo + hi) / 2;
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>((lo + hi) / 2);
    }
    return t;
  }();
  return table;
}

// Stage 1, lens distortion: the render resampled at the output pixel's undistorted position,
// summed over the taps (bilinear each).
inline void Resample(const CamSetup& cs, const float* color_buf, ptrdiff_t row, size_t i,
                     float rgb[3]) {
  const int taps = cs.taps;
  rgb[0] = rgb[1] = rgb[2] = 0;
  for (int t = 0; t < taps; ++t) {
    const size_t ti = i * taps + t;
    const float fu = cs.tap_fu[ti], fv = cs.tap_fv[ti];
    // (i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1); j0 + 1 is one read-back row lower.
    const float* p00 = &color_buf[4 * static_cast<size_t>(cs.tap_index[ti])];
    const float* p01 = p00 - row;
    for (int ch = 0; ch < 3; ++ch)
      rgb[ch] += (1 - fv) * ((1 - fu) * p00[ch] + fu * p00[4 + ch]) +
                 fv * ((1 - fu) * p01[ch] + fu * p01[4 + ch]);
  }
}

// Stage 3 (after exposure and vignetting), sensor noise: read + shot noise of standard normal
// deviate `z`.
inline float AddNoise(float x, float read2, float shot, float z) {
  const float sd = std::sqrt(read2 + shot * std::max(x, 0.0f));
  return x + sd * z;
}

// Stage 4's input: the tone curve's table index of linear value x (clamped to [0, 1]).
inline int ToneIndex(float x) {
  return x <= 0 ? 0 : (x >= 1 ? 65535 : static_cast<int>(x * 65535.0f + 0.5f));
}

}  // namespace

std::vector<uint8_t> camera_detail::MakeToneLut(double k) {
  std::vector<uint8_t> lut(65536);
  for (int i = 0; i < 65536; ++i) {
    const double y = std::log1p(k * i / 65535.0) / std::log1p(k);
    lut[i] = static_cast<uint8_t>(std::clamp(std::lround(255 * y), 0L, 255L));
  }
  return lut;
}

void CameraRig::Impl::SetupCamera(int c) {
  CamSetup& cs = cams[c];
  cs.cal = cals[c];
  const CameraCalibration& k = cs.cal;
  const int w = k.width, h = k.height;
  const double s = spec.supersample;
  cs.fxr = s * k.fx;
  cs.fyr = s * k.fy;
  // Undistorted normalised coordinates of every output pixel.
  std::vector<double> xs(static_cast<size_t>(w) * h), ys(xs.size());
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x, y;
      if (!k.Undistort((u - k.cx) / k.fx, (v - k.cy) / k.fy, &x, &y))
        throw std::invalid_argument("camera '" + k.name +
                                    "': the lens distortion cannot be inverted at pixel (" +
                                    std::to_string(u) + ", " + std::to_string(v) + ")");
      const size_t i = static_cast<size_t>(v) * w + u;
      xs[i] = x, ys[i] = y;
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  const double pad = 3 + s;
  cs.rw = static_cast<int>(std::ceil((xmax - xmin) * cs.fxr + 2 * pad));
  cs.rh = static_cast<int>(std::ceil((ymax - ymin) * cs.fyr + 2 * pad));
  cs.cxr = -xmin * cs.fxr + pad;
  cs.cyr = -ymin * cs.fyr + pad;
  // Resampling maps (read-back rows run bottom-up).
  cs.taps = s >= 1.5 ? 4 : 1;
  const size_t n = xs.size();
  cs.nearest.resize(n);
  cs.tap_index.resize(n * cs.taps);
  cs.tap_fu.resize(n * cs.taps);
  cs.tap_fv.resize(n * cs.taps);
  cs.gain.resize(n);
  const double corner2 = std::pow((w / 2.0) / k.fx, 2) + std::pow((h / 2.0) / k.fy, 2);
  for (size_t i = 0; i < n; ++i) {
    const double ur = cs.fxr * xs[i] + cs.cxr, vr = cs.fyr * ys[i] + cs.cyr;
    const int in = static_cast<int>(std::floor(ur + 0.5)),
              jn = static_cast<int>(std::floor(vr + 0.5));
    cs.nearest[i] = (cs.rh - 1 - jn) * cs.rw + in;
    for (int t = 0; t < cs.taps; ++t) {
      const double ou = cs.taps == 1 ? 0.0 : ((t & 1) ? 0.25 : -0.25) * s;
      const double ov = cs.taps == 1 ? 0.0 : ((t & 2) ? 0.25 : -0.25) * s;
      const double uu = ur + ou, vv = vr + ov;
      const int i0 = static_cast<int>(std::floor(uu)), j0 = static_cast<int>(std::floor(vv));
      cs.tap_index[i * cs.taps + t] = (cs.rh - 1 - j0) * cs.rw + i0;
      cs.tap_fu[i * cs.taps + t] = static_cast<float>(uu - i0);
      cs.tap_fv[i * cs.taps + t] = static_cast<float>(vv - j0);
    }
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    const double r2 = std::pow((u - k.cx) / k.fx, 2) + std::pow((v - k.cy) / k.fy, 2);
    cs.gain[i] = static_cast<float>(1 - spec.sensor.vignetting * std::pow(r2 / corner2, 2));
  }
}

// Distortion, exposure, noise and tone curve of output rows [v0, v1).
void CameraRig::Impl::Post(const CamSetup& cs, uint64_t key, CameraFrame& out, int v0,
                           int v1) const {
  const int w = cs.cal.width;
  uint8_t lut[256][3];
  for (int i = 0; i < 256; ++i) {
    const auto& b = i < scenarios::kNumClasses ? scenes::ClassColorBgr(static_cast<TerrainClass>(i))
                                               : kNoClassBgr;
    for (int ch = 0; ch < 3; ++ch) lut[i][ch] = b[ch];
  }
  const float exposure = static_cast<float>(std::pow(2.0, spec.appearance.exposure_ev));
  const float read2 = static_cast<float>(spec.sensor.read_noise * spec.sensor.read_noise);
  const float shot = static_cast<float>(spec.sensor.shot_noise);
  const bool noise = spec.sensor.noise;
  const float inv_taps = 1.0f / cs.taps;
  const float* gauss = NormalTable().data();
  const ptrdiff_t row = 4 * static_cast<ptrdiff_t>(cs.rw);
  for (int v = v0; v < v1; ++v) {
    uint8_t* img = out.image.ptr<uint8_t>(v);
    uint8_t* msk = out.mask.ptr<uint8_t>(v);
    uint8_t* idx = out.class_index.ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const uint8_t cls = class_buf[cs.nearest[i]];
      idx[u] = cls;
      for (int ch = 0; ch < 3; ++ch) msk[3 * u + ch] = lut[cls][ch];
      float rgb[3];
      Resample(cs, color_buf.data(), row, i, rgb);
      const float gn = exposure * cs.gain[i] * inv_taps;
      // One 64-bit draw per pixel: three 16-bit indices into the normal table.
      const uint64_t h = noise ? Mix64(key + i * 0x9E3779B97F4A7C15ULL) : 0;
      for (int ch = 0; ch < 3; ++ch) {
        float x = rgb[ch] * gn;
        if (noise) x = AddNoise(x, read2, shot, gauss[(h >> (16 * ch)) & 0xffff]);
        const int li = ToneIndex(x);
        img[3 * u + 2 - ch] = tone_lut[li];  // BGR
      }
    }
  }
}

}  // namespace lagr::sensors
