#include "core/particles.hpp"

namespace demcrete {

const char* material_name(Material m) {
  switch (m) {
    case Material::Concrete: return "concrete";
    case Material::Steel: return "steel";
  }
  return "?";
}

void ParticleStore::reserve(std::size_t n) {
  position.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  material.reserve(n);
  fixed.reserve(n);
}

Index ParticleStore::add(const Vec3& x, double r, double density, Material m, bool is_fixed,
                         const Vec3& v, const Vec3& w) {
  const double volume = 4.0 / 3.0 * kPi * r * r * r;
  const double mm = density * volume;
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(mm);
  material.push_back(m);
  fixed.push_back(is_fixed ? kFullyFixed : 0);
  return static_cast<Index>(position.size() - 1);
}

}  // namespace demcrete
