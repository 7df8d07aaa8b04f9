#include "build/lattice.hpp"

#include <cmath>

namespace demcrete {

namespace {

double cell_edge(double radius_m) { return 2.0 * std::sqrt(2.0) * radius_m; }
// A sphere counts as inside when it reaches out by no more than this.
double inside_tolerance(double radius_m) { return 1e-12 * cell_edge(radius_m); }

}  // namespace

std::vector<Vec3> fcc_block(const std::array<double, 3>& size_m, double radius_m) {
  std::vector<Vec3> centres;
  const double a = cell_edge(radius_m);
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  long cells[3];
  for (int d = 0; d < 3; ++d) cells[d] = static_cast<long>(std::floor(size_m[d] / a)) + 1;
  const double tolerance = inside_tolerance(radius_m);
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

// The sphere at (R, R, R) is the lowest on every axis: if it does not fit, none does.
bool fcc_block_holds_one(const std::array<double, 3>& size_m, double radius_m) {
  const double tolerance = inside_tolerance(radius_m);
  for (int d = 0; d < 3; ++d)
    if (!(radius_m + radius_m <= size_m[d] + tolerance)) return false;
  return true;
}

}  // namespace demcrete
