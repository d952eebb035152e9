#include "core/dsp.h"

#include "core/parallel.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdint>

namespace lagr::core::dsp {
namespace {
constexpr double kPi = 3.14159265358979323846;

Biquad Normalised(double b0, double b1, double b2, double a0, double a1, double a2) {
  Biquad q;
  q.b0 = b0 / a0, q.b1 = b1 / a0, q.b2 = b2 / a0, q.a1 = a1 / a0, q.a2 = a2 / a0;
  return q;
}

}  // namespace

Biquad Biquad::LowPass(double fs, double f, double q) {
  const double w = 2 * kPi * std::min(f, 0.49 * fs) / fs, c = std::cos(w),
               a = std::sin(w) / (2 * q);
  return Normalised((1 - c) / 2, 1 - c, (1 - c) / 2, 1 + a, -2 * c, 1 - a);
}
Biquad Biquad::HighPass(double fs, double f, double q) {
  const double w = 2 * kPi * std::min(f, 0.49 * fs) / fs, c = std::cos(w),
               a = std::sin(w) / (2 * q);
  return Normalised((1 + c) / 2, -(1 + c), (1 + c) / 2, 1 + a, -2 * c, 1 - a);
}
Biquad Biquad::BandPass(double fs, double f, double q) {
  const double w = 2 * kPi * std::min(f, 0.49 * fs) / fs, c = std::cos(w),
               a = std::sin(w) / (2 * q);
  return Normalised(a, 0, -a, 1 + a, -2 * c, 1 - a);
}
Biquad Biquad::Peak(double fs, double f, double q, double gain_db) {
  const double A = std::pow(10, gain_db / 40);
  const double w = 2 * kPi * std::min(f, 0.49 * fs) / fs, c = std::cos(w),
               a = std::sin(w) / (2 * q);
  return Normalised(1 + a * A, -2 * c, 1 - a * A, 1 + a / A, -2 * c, 1 - a / A);
}
Biquad Biquad::LowPass1(double fs, double f) {
  const double k = std::tan(kPi * std::min(f, 0.49 * fs) / fs);
  Biquad q;
  q.b0 = q.b1 = k / (1 + k);
  q.a1 = (k - 1) / (k + 1);
  return q;
}
Biquad Biquad::HighPass1(double fs, double f) {
  const double k = std::tan(kPi * std::min(f, 0.49 * fs) / fs);
  Biquad q;
  q.b0 = 1 / (1 + k);
  q.b1 = -q.b0;
  q.a1 = (k - 1) / (k + 1);
  return q;
}

namespace {

// N sections in cascade, sample by sample, their coefficients and state in locals.
template <int N>
void Cascade(Biquad* s, double* x, size_t n) {
  double b0[N], b1[N], b2[N], a1[N], a2[N], z1[N], z2[N];
  for (int k = 0; k < N; ++k) {
    b0[k] = s[k].b0, b1[k] = s[k].b1, b2[k] = s[k].b2, a1[k] = s[k].a1, a2[k] = s[k].a2;
    z1[k] = s[k].z1, z2[k] = s[k].z2;
  }
  for (size_t i = 0; i < n; ++i) {
    double v = x[i];
    for (int k = 0; k < N; ++k) {
      // Biquad::Step, term for term.
      const double y = b0[k] * v + z1[k];
      z1[k] = b1[k] * v - a1[k] * y + z2[k];
      z2[k] = b2[k] * v - a2[k] * y;
      v = y;
    }
    x[i] = v;
  }
  for (int k = 0; k < N; ++k) s[k].z1 = z1[k], s[k].z2 = z2[k];
}

// N parallel modes with gains g, sample by sample: y[i] += g_k * mode_k(x[i]) in mode order.
template <int N>
void Parallel(Biquad* s, const double* g, const double* x, double* y, size_t n) {
  double b0[N], b1[N], b2[N], a1[N], a2[N], z1[N], z2[N];
  for (int k = 0; k < N; ++k) {
    b0[k] = s[k].b0, b1[k] = s[k].b1, b2[k] = s[k].b2, a1[k] = s[k].a1, a2[k] = s[k].a2;
    z1[k] = s[k].z1, z2[k] = s[k].z2;
  }
  for (size_t i = 0; i < n; ++i) {
    const double v = x[i];
    double acc = y[i];
    for (int k = 0; k < N; ++k) {
      const double out = b0[k] * v + z1[k];
      z1[k] = b1[k] * v - a1[k] * out + z2[k];
      z2[k] = b2[k] * v - a2[k] * out;
      acc += g[k] * out;
    }
    y[i] = acc;
  }
  for (int k = 0; k < N; ++k) s[k].z1 = z1[k], s[k].z2 = z2[k];
}

}  // namespace

void ModalBank::Run(const double* x, double* y, size_t n) {
  for (size_t k = 0; k < m_.size(); k += 4) {
    Biquad* s = m_.data() + k;
    const double* g = g_.data() + k;
    switch (std::min<size_t>(4, m_.size() - k)) {
      case 1:
        Parallel<1>(s, g, x, y, n);
        break;
      case 2:
        Parallel<2>(s, g, x, y, n);
        break;
      case 3:
        Parallel<3>(s, g, x, y, n);
        break;
      default:
        Parallel<4>(s, g, x, y, n);
        break;
    }
  }
}

void CascadeInPlace(Biquad* s, size_t count, double* x, size_t n) {
  for (size_t k = 0; k < count; k += 4) {
    switch (std::min<size_t>(4, count - k)) {
      case 1:
        Cascade<1>(s + k, x, n);
        break;
      case 2:
        Cascade<2>(s + k, x, n);
        break;
      case 3:
        Cascade<3>(s + k, x, n);
        break;
      default:
        Cascade<4>(s + k, x, n);
        break;
    }
  }
}

void Chain::Run3(Chain (&c)[3], double* const (&x)[3], size_t n) {
  if (c[0].s_.size() != 1 || c[1].s_.size() != 1 || c[2].s_.size() != 1) {
    for (int k = 0; k < 3; ++k) c[k].Run(x[k], n);
    return;
  }
  Biquad q[3] = {c[0].s_[0], c[1].s_[0], c[2].s_[0]};
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) x[k][i] = q[k].Step(x[k][i]);
  for (int k = 0; k < 3; ++k) c[k].s_[0] = q[k];
}

void Chain::AddButterworthLowPass(double fs, double f, int order) {
  for (int k = 0; k < order / 2; ++k) {
    const double q = 1.0 / (2 * std::sin(kPi * (2 * k + 1) / (2.0 * order)));
    Add(Biquad::LowPass(fs, f, q));
  }
  if (order % 2) Add(Biquad::LowPass1(fs, f));
}
void Chain::AddButterworthHighPass(double fs, double f, int order) {
  for (int k = 0; k < order / 2; ++k) {
    const double q = 1.0 / (2 * std::sin(kPi * (2 * k + 1) / (2.0 * order)));
    Add(Biquad::HighPass(fs, f, q));
  }
  if (order % 2) Add(Biquad::HighPass1(fs, f));
}

ModalBank::ModalBank(double fs, double f0, double spacing, int modes, double eta, double gain) {
  for (int k = 0; k < modes; ++k) {
    const double f = f0 + k * spacing * (1 + 0.07 * k);  // slightly stretched like a plate
    if (f >= 0.45 * fs) break;
    m_.push_back(Biquad::BandPass(fs, f, 1.0 / eta));
    g_.push_back(gain / (1 + k));
    f_.push_back(f);
  }
}

SincInterpolator::SincInterpolator(double cutoff, int half_taps, int phases)
    : cutoff_(cutoff), phases_(phases) {
  // The kernel's zero crossings are 1 / (2 cutoff) input samples apart.
  reach_ = static_cast<int>(std::ceil(half_taps / (2 * cutoff)));
  const int taps = 2 * reach_;
  // Nearest-phase lookup: enough phases for < -70 dB timing error, within a bounded table.
  if (phases_ <= 0) phases_ = std::clamp(1024 * 1024 / taps, 64, 1024);
  const double beta = 8.0;
  table_.assign(static_cast<size_t>(phases_ + 1) * taps, 0.f);
  const double i0_beta = BesselI0(beta);
  // Rows of 64 phases over the cores: each row is written by one task (the same table at any
  // thread count).
  const int rows = (phases_ + 1 + 63) / 64;
  ParallelFor(rows, 0, [&](int64_t row, int) {
    std::vector<double> k(taps);
    for (int ph = static_cast<int>(row) * 64;
         ph <= std::min(phases_, static_cast<int>(row) * 64 + 63); ++ph) {
      const double frac = static_cast<double>(ph) / phases_;
      double sum = 0;
      std::fill(k.begin(), k.end(), 0.0);
      for (int t = 0; t < taps; ++t) {
        const double d = (t - reach_ + 1) - frac;  // distance from the position, in input samples
        const double u = d / reach_;
        if (std::abs(u) >= 1) continue;
        const double x = 2 * cutoff * d;
        const double sinc = std::abs(x) < 1e-12 ? 1.0 : std::sin(kPi * x) / (kPi * x);
        k[t] = 2 * cutoff * sinc * BesselI0(beta * std::sqrt(1 - u * u)) / i0_beta;
        sum += k[t];
      }
      for (int t = 0; t < taps; ++t)
        table_[static_cast<size_t>(ph) * taps + t] = static_cast<float>(sum > 0 ? k[t] / sum : 0);
    }
  });
}

namespace {

// The tail and the fixed reduction tree of the eight partial sums.
inline float Reduce(float* part, const float* xp, const float* k, int t, int taps) {
  for (; t < taps; ++t) part[0] += xp[t] * k[t];
  return ((part[0] + part[1]) + (part[2] + part[3])) + ((part[4] + part[5]) + (part[6] + part[7]));
}

// Eight independent partial sums: vectorisable without reassociating floating point.
float PartialSums(const float* xp, const float* k, int taps) {
  float part[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int t = 0;
  for (; t + 8 <= taps; t += 8)
    for (int j = 0; j < 8; ++j) part[j] += xp[t + j] * k[t + j];
  return Reduce(part, xp, k, t, taps);
}

// The same sums, the eight lanes in one AVX register: each lane's products and additions are
// those of PartialSums (no fused multiply-add), so the value is the same.
__attribute__((target("avx2"))) float PartialSumsAvx2(const float* xp, const float* k, int taps) {
  __m256 acc = _mm256_setzero_ps();
  int t = 0;
  for (; t + 8 <= taps; t += 8)
    acc = _mm256_add_ps(acc, _mm256_mul_ps(_mm256_loadu_ps(xp + t), _mm256_loadu_ps(k + t)));
  alignas(32) float part[8];
  _mm256_store_ps(part, acc);
  return Reduce(part, xp, k, t, taps);
}

bool HaveAvx2() {
  static const bool have = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return have;
}

}  // namespace

double SincInterpolator::Dot(const float* x, long n, int64_t base, int ph) const {
  const int taps = 2 * reach_;
  const float* k = &table_[static_cast<size_t>(ph) * taps];
  const long first = base - reach_ + 1;
  float acc = 0;
  if (first >= 0 && first + taps <= n) {
    acc = HaveAvx2() ? PartialSumsAvx2(x + first, k, taps) : PartialSums(x + first, k, taps);
  } else {
    for (int t = 0; t < taps; ++t) {
      const long i = first + t;
      if (i >= 0 && i < n) acc += x[i] * k[t];
    }
  }
  return acc;
}

void SincInterpolator::AtInPlace(const float* x, long n, double* v, size_t m) const {
  for (size_t j = 0; j < m; ++j) v[j] = At(x, n, v[j]);
}

// Stops once a term is below 1e-17 of the sum: less than half an ulp, so no later (smaller) term
// could change it.
double BesselI0(double x) {
  double sum = 1, term = 1;
  for (int k = 1; k < 200; ++k) {
    term *= (x / (2 * k)) * (x / (2 * k));
    sum += term;
    if (term < sum * 1e-17) break;
  }
  return sum;
}

KaiserSinc::KaiserSinc(double fc, double half, double beta)
    : fc_(fc), half_(half), beta_(beta), i0_beta_(BesselI0(beta)) {}

double KaiserSinc::operator()(double d) const {
  d = std::fabs(d);
  if (d >= half_) return 0.0;
  const double a = kPi * fc_ * d;
  const double sinc = d == 0 ? 1.0 : std::sin(a) / a;
  const double u = d / half_;
  return fc_ * sinc * BesselI0(beta_ * std::sqrt(1 - u * u)) / i0_beta_;
}

double LanczosAt(std::span<const float> x, double p, int half_taps) {
  const double fl = std::floor(p);
  if (p == fl && fl >= 0 && fl < static_cast<double>(x.size())) return x[static_cast<size_t>(fl)];
  const auto i0 = static_cast<int64_t>(fl);
  double s = 0;
  for (int64_t i = i0 - half_taps + 1; i <= i0 + half_taps; ++i) {
    if (i < 0 || i >= static_cast<int64_t>(x.size())) continue;
    const double d = p - static_cast<double>(i);
    const double a = kPi * d, b = a / half_taps;
    s += x[static_cast<size_t>(i)] * (std::sin(a) / a) * (std::sin(b) / b);
  }
  return s;
}

}  // namespace lagr::core::dsp
