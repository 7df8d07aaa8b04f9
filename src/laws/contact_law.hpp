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

// The Coulomb shear of a contact with normal force F <= 0 (SPEC 3.4): the shear
// (N, force on the second body) is updated in place from the tangential
// displacement increment of the second body relative to the first, within
// |F_s| <= -F tan(phi). Returns the frictional work of this increment. Same rule
// as limited_spring_increment (laws/concrete_law.hpp): slip down to a limit that
// dropped since the last step, then slip beyond the limit.
inline double coulomb_shear(double normal_force, Vec3& shear, const Vec3& tangential_increment, double ks,
                            double tan_phi) {
  const double limit = -normal_force * tan_phi;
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
  return dissipated;
}

// An elastic contact: overlap > 0 m, F = -K_n overlap, and its Coulomb shear.
inline ContactOutcome frictional_contact(double overlap, Vec3& shear, const Vec3& tangential_increment,
                                         double kn, double ks, double tan_phi) {
  const double normal_force = -kn * overlap;
  return {normal_force, coulomb_shear(normal_force, shear, tangential_increment, ks, tan_phi)};
}

}  // namespace demcrete
