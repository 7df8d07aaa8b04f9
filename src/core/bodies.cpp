#include "core/bodies.hpp"

#include <algorithm>
#include <cmath>

namespace demcrete {

Vec3 RigidBody::nose_tip() const {
  const double tip = nose == NoseShape::Flat ? nose_base_z : nose_base_z + radius;
  return position + axis() * tip;
}

double RigidBody::extent() const {
  const double front = nose == NoseShape::Flat ? std::hypot(nose_base_z, radius) : nose_base_z + radius;
  return std::max(front, std::hypot(tail_z, radius));
}

double RigidBody::signed_distance(const Vec3& x, Vec3& outward_normal) const {
  const Vec3 q = orientation.conjugate() * (x - position);  // body frame
  const double rho = std::hypot(q.x(), q.y());
  const Vec3 radial = rho > 0.0 ? Vec3(q.x() / rho, q.y() / rho, 0.0) : Vec3::UnitX();
  double distance;
  Vec3 normal_body;
  if (nose == NoseShape::Hemispherical && q.z() > nose_base_z) {
    const Vec3 from_centre = q - Vec3(0, 0, nose_base_z);
    const double r = from_centre.norm();
    distance = r - radius;
    normal_body = r > 0.0 ? Vec3(from_centre / r) : Vec3::UnitZ();
  } else if (rho <= radius && q.z() >= tail_z && q.z() <= nose_base_z) {
    // Inside the cylinder: leave through the nearest face.
    const double to_side = radius - rho;
    const double to_nose = nose == NoseShape::Flat ? nose_base_z - q.z() : 1e300;
    const double to_tail = q.z() - tail_z;
    if (to_side <= to_nose && to_side <= to_tail) {
      distance = -to_side;
      normal_body = radial;
    } else if (to_nose <= to_tail) {
      distance = -to_nose;
      normal_body = Vec3::UnitZ();
    } else {
      distance = -to_tail;
      normal_body = -Vec3::UnitZ();
    }
  } else {
    // Outside the cylinder: closest point on the solid cylinder.
    const double rho_c = std::min(rho, radius);
    const double z_c = std::clamp(q.z(), tail_z, nose_base_z);
    const Vec3 closest = radial * rho_c + Vec3(0, 0, z_c);
    const Vec3 gap = q - closest;
    distance = gap.norm();
    normal_body = distance > 0.0 ? Vec3(gap / distance) : Vec3::UnitZ();
  }
  outward_normal = orientation * normal_body;
  return distance;
}

RigidBody make_missile(const MissileParams& p) {
  RigidBody b;
  b.mass = p.mass_kg;
  b.radius = 0.5 * p.diameter_m;
  b.nose = p.nose == NoseShape::Ogive ? NoseShape::Hemispherical : p.nose;  // ogive: not yet, see docs/model.md
  const double a = b.radius;
  const double area = kPi * a * a;
  const double cap_volume = b.nose == NoseShape::Hemispherical ? 2.0 / 3.0 * kPi * a * a * a : 0.0;
  // Cylinder length: given, or what the density leaves after the nose.
  double length = p.length_m > 0.0 ? p.length_m : (p.mass_kg / p.density_kg_m3 - cap_volume) / area;
  length = std::max(length, 1e-3 * a);
  // Centre of mass of cylinder [0, L] plus cap beyond L (cap centroid 3a/8 past L).
  const double v_cyl = area * length;
  const double z_com = (v_cyl * 0.5 * length + cap_volume * (length + 3.0 * a / 8.0)) / (v_cyl + cap_volume);
  b.tail_z = -z_com;
  b.nose_base_z = length - z_com;
  // Inertia of a uniform solid cylinder about its centre of mass (the cap is
  // neglected in the inertia; the missile does not rotate in the reference cases).
  const double ixx = p.mass_kg * (3.0 * a * a + length * length) / 12.0;
  b.inertia_body = Vec3(ixx, ixx, 0.5 * p.mass_kg * a * a);
  b.tan_friction = std::tan(deg_to_rad(p.friction_deg));
  return b;
}

}  // namespace demcrete
