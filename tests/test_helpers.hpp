// Small builders shared by the engine tests.
#pragma once
#include "core/simulation.hpp"

namespace demcrete::test {

// A simulation with no particles, no damping, no gravity, frictionless contacts
// unless the test says otherwise.
inline Simulation empty_simulation(double young_pa = 30e9) {
  Simulation sim;
  sim.params.concrete.young_pa = young_pa;
  sim.params.simulation.damping = 0.0;
  sim.params.simulation.gravity = Vec3::Zero();
  sim.params.simulation.cohesive = false;
  return sim;
}

inline Wall plane(const Vec3& point, const Vec3& normal, double friction_deg = 0.0) {
  Wall w;
  w.point = point;
  w.normal = normal.normalized();
  w.tan_friction = std::tan(deg_to_rad(friction_deg));
  return w;
}

}  // namespace demcrete::test
