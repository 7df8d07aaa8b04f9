#include "build/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace demcrete {

namespace {

// The low 21 bits of v spread to every third bit (bit b goes to bit 3b).
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffull;
  v = (v | v << 16) & 0x1f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

}  // namespace

std::vector<std::size_t> morton_order(const std::vector<Vec3>& points, double cell_m) {
  if (!(cell_m > 0.0)) throw std::invalid_argument("morton_order: the cell edge must be > 0");
  const std::size_t n = points.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  if (n == 0) return order;
  Vec3 lo = points[0];
  for (const Vec3& x : points) lo = lo.cwiseMin(x);
  // 21 bits per axis; a cloud wider than 2^21 cells shares the last cells.
  constexpr double kMaxCell = 2097151.0;
  std::vector<std::uint64_t> key(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::uint64_t c[3];
    for (int a = 0; a < 3; ++a) c[a] = static_cast<std::uint64_t>(std::min(std::floor((points[k][a] - lo[a]) / cell_m), kMaxCell));
    key[k] = spread_bits(c[0]) | spread_bits(c[1]) << 1 | spread_bits(c[2]) << 2;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return order;
}

}  // namespace demcrete
