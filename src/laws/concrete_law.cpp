#include "laws/concrete_law.hpp"

namespace demcrete {

double concrete_stored_energy(const ConcreteLinkConstants& c, const LinkHistory& h, double opening) {
  if (h.state == LinkState::Broken) return 0.0;
  // Re-evaluating on a copy of an already updated history returns the same
  // force and leaves the maxima alone: the law depends only on (u, history).
  LinkHistory probe = h;
  const double force = concrete_normal_force(c, probe, opening);
  const double opening_from_origin = opening + plastic_closure(c, probe);
  // In tension from D_init the unloading line runs through D_init (no force while slack).
  if (c.tension_from_initial && opening_from_origin > 0.0) return 0.5 * force * opening;
  return 0.5 * force * opening_from_origin;  // F and w have the same sign on every branch
}

double concrete_contact_stored_energy(const ConcreteLinkConstants& c, const LinkHistory& h, double closure) {
  LinkHistory probe = h;
  const double force = concrete_contact_force(c, probe, closure);
  if (force == 0.0) return 0.0;
  const double stiffness = probe.max_closure > 0.0 ? unloading_stiffness(c, probe.max_closure) : c.normal_stiffness;
  return 0.5 * force * force / stiffness;
}

double shear_moment_stored_energy(const Vec3& shear, const Vec3& moment, double shear_stiffness,
                                  double rolling_stiffness) {
  double energy = 0.0;
  if (shear_stiffness > 0.0) energy += 0.5 * shear.squaredNorm() / shear_stiffness;
  if (rolling_stiffness > 0.0) energy += 0.5 * moment.squaredNorm() / rolling_stiffness;
  return energy;
}

}  // namespace demcrete
