// Compression-only frictional contact (SPEC 3.4, 3.7): F = -K_n * overlap,
// incremental shear with a Coulomb limit |F_s| <= -F tan(phi), no cohesion.
#pragma once
#include <cmath>

#include "core/vec.hpp"

namespace demcrete {

struct ContactOutcome {
  double normal_force;  // N, SPEC sign: < 0 in compression
  double dissipated;    // J, frictional work in this increment
};

// overlap > 0 m; shear (N, force on the second body) is updated in place from the
// tangential displacement increment of the second body relative to the first.
inline ContactOutcome frictional_contact(double overlap, Vec3& shear, const Vec3& tangential_increment,
                                         double kn, double ks, double tan_phi) {
  const double normal_force = -kn * overlap;
  const double limit = -normal_force * tan_phi;
  // Same rule as limited_spring_increment (laws/concrete_law.hpp): slip down to a
  // limit that dropped since the last step, then slip beyond the limit.
  double dissipated = 0.0;
  const double before2 = shear.squaredNorm();
  if (before2 > limit * limit) {
    if (ks > 0.0) dissipated += 0.5 * (before2 - limit * limit) / ks;
    shear *= limit / std::sqrt(before2);
  }
  shear -= ks * tangential_increment;
  const double magnitude = shear.norm();
  if (magnitude > limit) {
    // The slip beyond the limit, (|F_trial| - limit)/K_s, is done against the limit force.
    if (ks > 0.0) dissipated += limit * (magnitude - limit) / ks;
    shear *= limit / magnitude;
  }
  return {normal_force, dissipated};
}

}  // namespace demcrete
