#include "perception/mode_filter.h"

#include <array>
#include <stdexcept>

namespace lagr::perception {

std::vector<triallog::TerrainClass> ModeFilter(const std::vector<triallog::TerrainClass>& p,
                                               int width) {
  if (width < 1 || width % 2 == 0)
    throw std::invalid_argument("mode filter width must be odd and >= 1, got " +
                                std::to_string(width));
  const long n = static_cast<long>(p.size()), h = width / 2;
  std::vector<triallog::TerrainClass> out(p.size());
  for (long i = 0; i < n; ++i) {
    std::array<int, triallog::kNumClasses> votes{};
    const long a = std::max(0L, i - h), b = std::min(n - 1, i + h);
    for (long k = a; k <= b; ++k) ++votes[static_cast<int>(p[k])];
    int best = votes[static_cast<int>(p[i])];
    triallog::TerrainClass label = p[i];
    for (long k = a; k <= b; ++k) {
      const int v = votes[static_cast<int>(p[k])];
      if (v > best) best = v, label = p[k];
    }
    out[i] = label;
  }
  return out;
}

}  // namespace lagr::perception
