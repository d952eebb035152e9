#include "core/format.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace lagr::core {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

std::string Fixed(double v, int decimals) {
  char b[400];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string General(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v == 0 ? 0.0 : v);
  return b;
}

std::string Full(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

double RoundTo(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double nudged = v + std::copysign(std::abs(v) * 1e-9, v);
  return std::round(nudged * scale) / scale;
}

std::string Rounded(double v, int decimals) { return Fixed(RoundTo(v, decimals), decimals); }

std::string Hex64(uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

}  // namespace lagr::core
