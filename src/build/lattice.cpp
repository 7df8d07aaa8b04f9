#include "build/lattice.hpp"

#include <cmath>

namespace demcrete {

std::vector<Vec3> fcc_block(const std::array<double, 3>& size_m, double radius_m) {
  std::vector<Vec3> centres;
  const double a = 2.0 * std::sqrt(2.0) * radius_m;  // cubic cell edge
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  long cells[3];
  for (int d = 0; d < 3; ++d) cells[d] = static_cast<long>(std::floor(size_m[d] / a)) + 1;
  const double tolerance = 1e-12 * a;
  for (long k = 0; k < cells[2]; ++k)
    for (long j = 0; j < cells[1]; ++j)
      for (long i = 0; i < cells[0]; ++i)
        for (const Vec3& b : basis) {
          const Vec3 x = (Vec3(i, j, k) + b) * a + Vec3::Constant(radius_m);
          bool inside = true;
          for (int d = 0; d < 3; ++d) inside = inside && x[d] + radius_m <= size_m[d] + tolerance;
          if (inside) centres.push_back(x);
        }
  return centres;
}

}  // namespace demcrete
