// Particle store, structure of arrays (SPEC 1): one array per quantity so the
// hot loops stream only what they use.
#pragma once
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

// ParticleStore::fixed values: 0 free; kFullyFixed, every DOF prescribed (it
// keeps its velocity and spin); kAxialPrescribed, only z prescribed (it keeps its
// z velocity) while x, y and the rotations follow the forces: the clamped end
// layers of a specimen on frictionless platens.
inline constexpr std::uint8_t kFullyFixed = 1;
inline constexpr std::uint8_t kAxialPrescribed = 2;

enum class Material : std::uint8_t { Concrete = 0, Steel = 1 };

const char* material_name(Material m);

struct ParticleStore {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s   (leapfrog: at t - dt/2 between steps)
  std::vector<Vec3> angular_velocity;  // rad/s (leapfrog: at t - dt/2 between steps)
  std::vector<Vec3> force;             // N, sum of interaction forces at t
  std::vector<Vec3> torque;            // N m
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<Material> material;
  std::vector<std::uint8_t> fixed;     // 0, kFullyFixed or kAxialPrescribed (above)

  std::size_t size() const { return position.size(); }
  // kg m^2, 2/5 m R^2 of a solid sphere: computed, not stored (8 bytes per DE:
  // docs/performance.md), with the arithmetic add() always used.
  double inertia(std::size_t p) const { return 0.4 * mass[p] * radius[p] * radius[p]; }
  void reserve(std::size_t n);
  // Appends a sphere; mass and inertia follow from the density (SPEC 1).
  Index add(const Vec3& x, double radius, double density, Material m, bool fixed,
            const Vec3& v = Vec3::Zero(), const Vec3& w = Vec3::Zero());
};

}  // namespace demcrete
