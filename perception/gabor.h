#pragma once
// The Gabor-bank baseline of thesis §6.3 (SPEC.md §8; Fogel and Sagi 1989): "gabor" (144-D,
// grayscale) and "gabor_rgb" (the same 144 followed by mean R, G, B: 147-D).
//
// The thesis gives only the length (144, "dependent on the various kernels and rotations").
// Our choices (docs/vae.md):
//  - 6 scales x 12 orientations = 72 complex Gabor filters; 2 statistics each = 144.
//    Wavelengths lambda_s = 3 * sqrt(2)^s px, s = 0..5 (3 to 17 px: from the finest texture a
//    28 px patch resolves to about half its side); orientations theta_k = k * 15 deg, k = 0..11
//    (theta = the direction of the wave vector in image axes, x right, y down).
//  - Envelope sigma = 0.56 lambda (a one-octave bandwidth), aspect gamma = 0.5; kernel side
//    2 * ceil(3 sigma) + 1. Even (cosine) part made zero-mean, both parts divided by the sum of
//    the Gaussian envelope, so a flat patch responds 0 and a unit-amplitude grating of the
//    filter's own wavelength and orientation about 0.5.
//  - Input: the BGR image converted to gray in [0, 1] (OpenCV's BGR2GRAY weights). The filters
//    run over the whole image (border: reflect-101), so a patch's responses see up to the
//    kernel radius of context beyond the patch; the statistics are over the patch's pixels.
//  - Statistics per filter: mean and standard deviation of the response magnitude over the
//    patch. Row order: scale-major, then orientation, then (mean, std).
#include <memory>

#include "perception/patch_features.h"

namespace lagr::perception {

inline constexpr int kGaborScales = 6, kGaborOrientations = 12;

/// Wavelength of scale `s`, px.
double GaborWavelength(int s);
/// Orientation of index `k`, rad.
double GaborOrientation(int k);

/// The 144-D grayscale Gabor bank ("gabor"), or with `with_rgb` the 147-D "gabor_rgb".
std::unique_ptr<PatchFeatures> MakeGabor(int patch_px = 28, bool with_rgb = false);

}  // namespace lagr::perception
