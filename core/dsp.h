#pragma once
// Small DSP building blocks for the signal models: biquads (RBJ cookbook designs), Butterworth
// cascades, modal resonator banks, and a windowed-sinc resampler for arbitrary (drifting) rates.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace lagr::core::dsp {

/// Direct-form-II-transposed biquad.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
  double z1 = 0, z2 = 0;
  double Step(double x) {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
  static Biquad LowPass(double fs, double f, double q);
  static Biquad HighPass(double fs, double f, double q);
  static Biquad BandPass(double fs, double f, double q);  ///< 0 dB peak gain
  static Biquad Peak(double fs, double f, double q, double gain_db);
  /// First-order sections as biquads (b2 = a2 = 0).
  static Biquad LowPass1(double fs, double f);
  static Biquad HighPass1(double fs, double f);
};

/// Runs the biquads s[0, count) in cascade over x[0, n) in place, sample by sample through up to
/// four sections at a time with their state in registers. Each section does the arithmetic of
/// Biquad::Step in the same order, so the values are those of calling Step() per section and
/// sample; the sections' state is updated.
void CascadeInPlace(Biquad* s, size_t count, double* x, size_t n);

/// A cascade of biquads.
class Chain {
 public:
  void Add(const Biquad& b) { s_.push_back(b); }
  /// Butterworth low-pass of `order` at f (-3 dB), as biquads plus a first-order section.
  void AddButterworthLowPass(double fs, double f, int order);
  void AddButterworthHighPass(double fs, double f, int order);
  double Step(double x) {
    for (auto& b : s_) x = b.Step(x);
    return x;
  }
  void Process(double* x, size_t n) {
    for (auto& b : s_)
      for (size_t i = 0; i < n; ++i) x[i] = b.Step(x[i]);
  }
  /// The same values as Process() (and as Step() per sample), faster: CascadeInPlace().
  void Run(double* x, size_t n) { CascadeInPlace(s_.data(), s_.size(), x, n); }
  /// Run() of three chains over their own blocks x[0], x[1], x[2]; single-section chains
  /// interleaved sample by sample (three independent recurrences at once): the same values.
  static void Run3(Chain (&c)[3], double* const (&x)[3], size_t n);
  bool empty() const { return s_.empty(); }

 private:
  std::vector<Biquad> s_;
};

/// A bank of parallel modal resonators y = sum g_k * BP_k(x): the ringing of a panel or mast.
class ModalBank {
 public:
  /// Modes at f0, f0 + spacing, ... with loss factor eta (Q = 1/eta), gains falling as 1/k.
  ModalBank(double fs, double f0, double spacing, int modes, double eta, double gain);
  ModalBank() = default;
  /// Multiplies mode k's gain by shape[k] (a mode shape's value at the output point); modes
  /// beyond shape's size keep theirs.
  void ScaleModes(const std::vector<double>& shape) {
    for (size_t k = 0; k < g_.size() && k < shape.size(); ++k) g_[k] *= shape[k];
  }
  /// Frequency of mode k, Hz (as placed by the constructor).
  double ModeHz(size_t k) const { return k < f_.size() ? f_[k] : 0.0; }
  size_t size() const { return m_.size(); }
  /// y[i] += Step(x[i]) for i in [0, n), the same values, faster (the modes' state in locals,
  /// up to four modes at a time; each sample's terms added in mode order).
  void Run(const double* x, double* y, size_t n);
  double Step(double x) {
    double y = 0;
    for (size_t k = 0; k < m_.size(); ++k) y += g_[k] * m_[k].Step(x);
    return y;
  }

 private:
  std::vector<Biquad> m_;
  std::vector<double> g_, f_;
};

/// std::floor(x) as an integer, without a library call (exact for |x| < 2^63).
inline int64_t FloorToInt(double x) {
  const auto t = static_cast<int64_t>(x);  // truncates toward zero
  return static_cast<double>(t) > x ? t - 1 : t;
}
/// std::round(x) (halfway cases away from zero, the sign of zero kept), without a library call:
/// the same value for every finite x.
inline double RoundHalfAway(double x) {
  if (!(std::fabs(x) < 0x1p52)) return x;  // already an integer (or not finite)
  const auto t = static_cast<int64_t>(x);
  const double frac = x - static_cast<double>(t);  // exact
  // Branch-free: the fraction of a dithered value is random.
  const int64_t up = frac >= 0.5, down = frac <= -0.5;
  return std::copysign(static_cast<double>(t + up - down), x);
}

/// Windowed-sinc (Kaiser) interpolation of a uniformly sampled stream at arbitrary positions,
/// band-limited to `cutoff` (a fraction of the input rate, < 0.5).
class SincInterpolator {
 public:
  /// `half_taps` zero crossings of the (scaled) kernel on each side; `phases` <= 0 picks a
  /// table size for < -70 dB timing error.
  SincInterpolator(double cutoff, int half_taps = 12, int phases = 0);
  /// Value at fractional input index `pos` of `x` (indices outside [0, n) read as 0).
  double At(const float* x, long n, double pos) const {
    const int64_t base = FloorToInt(pos);
    // The nearest phase: lround of a non-negative value, without a library call.
    const double u = (pos - static_cast<double>(base)) * phases_;
    const auto ph = static_cast<int64_t>(u);
    const int64_t up = u - static_cast<double>(ph) >= 0.5;  // branch-free: the phase is random
    return Dot(x, n, base, static_cast<int>(ph + up));
  }
  /// At() of every position v[0, m), in place.
  void AtInPlace(const float* x, long n, double* v, size_t m) const;
  /// Input samples needed on each side of a position.
  int reach() const { return reach_; }

 private:
  double Dot(const float* x, long n, int64_t base, int ph) const;
  double cutoff_;
  int reach_, phases_;
  std::vector<float> table_;  // (phases + 1) x (2 * reach) taps
};

/// The modified Bessel function of the first kind, order 0 (power series, to full precision).
double BesselI0(double x);

/// A Kaiser-windowed sinc low-pass kernel in input-sample units: cut-off `fc` (1 = the input's
/// Nyquist frequency), zero for |d| >= `half` samples, window parameter `beta`.
class KaiserSinc {
 public:
  KaiserSinc(double fc, double half, double beta);
  /// The kernel's weight at distance `d` samples from the output position.
  double operator()(double d) const;
  double half() const { return half_; }

 private:
  double fc_, half_, beta_, i0_beta_;
};

/// Lanczos-windowed sinc value of `x` at fractional index `p` from the 2 * `half_taps` nearest
/// samples (samples outside `x` are skipped); a sample itself at an integer index inside `x`.
double LanczosAt(std::span<const float> x, double p, int half_taps = 8);

}  // namespace lagr::core::dsp
