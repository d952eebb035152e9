#pragma once
// Seeded random functions and fields the scene builder draws its layouts from (scenes/scene.cc):
// a smooth 1-D wobble for strip boundaries, and Gaussian random fields filtered in the spatial
// frequency domain for ground roughness (ISO 8608 power law) and blob-shaped patches (a
// Gaussian correlation). The draws consume `rng` in a fixed order, so a seed gives one layout.
#include <opencv2/core.hpp>

#include <vector>

#include "core/rng.h"

namespace lagr::scenes {

/// Smooth random 1-D function with a given rms and typical wavelength: seeded Gaussian noise on
/// knots a sixteenth of a wavelength apart, smoothed by a Gaussian kernel (standard deviation a
/// quarter wavelength) and interpolated linearly; defined on [-kSpan, kSpan] m, held beyond.
class Wobble {
 public:
  static constexpr double kSpan = 200.0;
  Wobble(core::Rng& rng, double rms, double wavelength);
  double operator()(double u) const;

 private:
  double step_;
  std::vector<double> v_;
};

/// Gaussian random field with a radial power law |kappa|^-(w+1) between two spatial frequencies
/// (cycles/m), scaled to the given rms: a 2-D surface whose 1-D transects follow ISO 8608's n^-w.
/// nx x ny cells of `cell` m (CV_64F, rows along y).
cv::Mat RoughnessField(core::Rng& rng, int nx, int ny, double cell, double w, double n_lo,
                       double n_hi, double rms);

/// Unit-variance Gaussian random field with a Gaussian correlation of length `length` m (the
/// spatial kernel's standard deviation is length / 2): blobs of about that size where it is high.
cv::Mat BlobField(core::Rng& rng, int nx, int ny, double cell, double length);

/// z with P(N(0,1) > z) = q: the threshold that makes a unit-variance field exceed it on a
/// fraction q of its area.
double UpperQuantile(double q);

}  // namespace lagr::scenes
