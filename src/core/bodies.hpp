// Rigid bodies other than DEs: walls (planes with a prescribed velocity) and
// rigid bodies with their own shape (the missile) (SPEC 1, 3.7).
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "core/params.hpp"
#include "core/vec.hpp"
#include "laws/link_state.hpp"

namespace demcrete {

struct Wall {
  Vec3 point = Vec3::Zero();     // m, a point of the plane (moves with the wall)
  Vec3 normal = Vec3::UnitZ();   // unit, towards the DEs
  Vec3 velocity = Vec3::Zero();  // m/s, prescribed
  double tan_friction = 0.0;
  Vec3 force = Vec3::Zero();     // N, exerted by the DEs on the wall in the last step

  // Signed distance from the plane to a point (> 0 on the DE side).
  double distance(const Vec3& x) const { return (x - point).dot(normal); }
};

// Axisymmetric rigid body along its body z axis, nose towards +z: a cylinder of
// radius `radius` between z = tail_z and z = nose_base_z, closed by a flat face or
// a hemisphere beyond nose_base_z. Body coordinates are centred on the centre of mass.
struct RigidBody {
  double mass = 1.0;                     // kg
  Vec3 inertia_body = Vec3::Ones();      // kg m^2, principal moments about the body axes
  Vec3 position = Vec3::Zero();          // m, centre of mass
  Vec3 velocity = Vec3::Zero();          // m/s (t - dt/2)
  Vec3 angular_velocity = Vec3::Zero();  // rad/s, world frame (t - dt/2)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Vec3 force = Vec3::Zero();             // N, from the DEs, last step
  Vec3 torque = Vec3::Zero();            // N m, about the centre of mass
  bool fixed = false;                    // true: keeps its velocity (kinematic)

  NoseShape nose = NoseShape::Flat;
  double radius = 0.1;                   // m
  double tail_z = -0.5;                  // m, body frame
  double nose_base_z = 0.5;              // m, body frame: end of the cylinder
  double tan_friction = 0.0;

  Vec3 axis() const { return orientation * Vec3::UnitZ(); }
  // Foremost point of the nose along the axis.
  Vec3 nose_tip() const;
  // Largest distance from the centre of mass to the surface.
  double extent() const;
  // Signed distance from the body surface to x (< 0 inside) and the outward
  // unit normal at the closest surface point.
  double signed_distance(const Vec3& x, Vec3& outward_normal) const;
};

// A flat-nosed (or hemispherical-nosed) solid cylinder of given mass and
// diameter; the length follows from the density unless given (SPEC 1).
RigidBody make_missile(const MissileParams& p);

// A contact between a DE and a wall or rigid body, with its shear history.
// body < n_walls: a wall; otherwise rigid body (body - n_walls).
struct BodyContact {
  Index body;
  Index particle;
  Vec3 shear = Vec3::Zero();             // N, on the DE
  Vec3 force_on_particle = Vec3::Zero(); // N, last step
  Vec3 torque_on_particle = Vec3::Zero();
  Vec3 contact_point = Vec3::Zero();     // m, last step
  double normal_force = 0.0;             // N, SPEC sign (< 0: compression)
  double dissipated = 0.0;               // J, friction in the last step
  double plastic = 0.0;                  // J, compaction in the last step (missile.contact_hardening)
  double stored = 0.0;                   // J, elastic energy of the normal and shear springs, last step
  double overlap = 0.0;                  // m
  // The contact's compaction history (missile.contact_hardening): delta_max, its branch.
  double max_closure = 0.0;              // m
  LinkState state = LinkState::Elastic;
};

}  // namespace demcrete
