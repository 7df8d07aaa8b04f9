// The peer benchmark's bonded block (../shared/bench/make_block.py), built in
// memory for the micro-benchmarks: an FCC lattice of equal spheres (R = 5 mm,
// touching nearest neighbours), the bottom layer clamped, the top layer moving
// down at 0.5 m/s, cohesive links within lambda = 1.5, damping 0.1.
#pragma once
#include <cmath>

#include "core/simulation.hpp"

namespace demcrete::bench {

inline Simulation bonded_block(std::size_t n_target, bool cohesive = true) {
  const double r = 0.005, v_top = 0.5;
  const double a = 2.0 * std::sqrt(2.0) * r;
  const long cells = std::max(1L, std::lround(std::cbrt(static_cast<double>(n_target) / 4.0)));
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  Simulation sim;
  sim.params.simulation.damping = 0.1;
  sim.params.simulation.gravity = Vec3::Zero();
  sim.params.simulation.cohesive = cohesive;
  sim.params.concrete.interaction_range = 1.5;
  const double z_max = (static_cast<double>(cells - 1) + 0.5) * a;
  sim.particles.reserve(static_cast<std::size_t>(4 * cells * cells * cells));
  // Same order as make_block.py: i, j, k, then the four basis points.
  for (long i = 0; i < cells; ++i)
    for (long j = 0; j < cells; ++j)
      for (long k = 0; k < cells; ++k)
        for (const auto& b : basis) {
          const Vec3 x((i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a);
          const bool bottom = x.z() < 0.5 * r, top = x.z() > z_max - 0.5 * r;
          sim.particles.add(x, r, sim.params.concrete.density_kg_m3, Material::Concrete, bottom || top,
                            top ? Vec3(0, 0, -v_top) : Vec3::Zero());
        }
  sim.initialise();
  return sim;
}

// Bytes held by the engine's per-DE and per-interaction arrays (capacities).
struct Footprint {
  double particle_bytes = 0.0;     // ParticleStore, the per-DE index offsets and the frozen flags
  double interaction_bytes = 0.0;  // InteractionStore arrays and the second-role index
};

template <class V>
double capacity_bytes(const V& v) {
  return static_cast<double>(v.capacity() * sizeof(typename V::value_type));
}

inline Footprint footprint(const Simulation& sim) {
  const ParticleStore& P = sim.particles;
  const InteractionStore& s = sim.interactions;
  Footprint f;
  f.particle_bytes = capacity_bytes(P.position) + capacity_bytes(P.velocity) + capacity_bytes(P.angular_velocity) +
                     capacity_bytes(P.force) + capacity_bytes(P.torque) + capacity_bytes(P.radius) +
                     capacity_bytes(P.mass) + capacity_bytes(P.material) +
                     capacity_bytes(P.fixed) + capacity_bytes(s.first_offset) + capacity_bytes(s.second_offset) +
                     static_cast<double>(sim.scratch_bytes());
  f.interaction_bytes = capacity_bytes(s.first) + capacity_bytes(s.second) +
                        capacity_bytes(s.history) + capacity_bytes(s.shear_force) + capacity_bytes(s.moment) +
                        capacity_bytes(s.normal_force) + capacity_bytes(s.second_list) +
                        capacity_bytes(s.second_list_first);
  return f;
}

}  // namespace demcrete::bench
