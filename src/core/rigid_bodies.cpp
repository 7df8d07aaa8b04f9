// Motion of the walls (prescribed velocity) and of the rigid bodies (SPEC 3.7:
// the missile): Newton-Euler with the forces the DEs exert on them, the works
// of the boundary and of gravity, and the rotation bound of their contact lists.
#include "core/simulation.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace demcrete {

void Simulation::integrate_walls_and_bodies(double& kinetic) {
  const double step = dt;
  const Vec3 gravity = params.simulation.gravity;
  for (Wall& w : walls) {
    // w.force is what the DEs exert on the wall: the wall does minus its power.
    energy.boundary_work -= w.force.dot(w.velocity) * step;
    w.point += w.velocity * step;
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    RigidBody& body = bodies[b];
    const Mat3 rotation = body.orientation.toRotationMatrix();
    const Mat3 inertia = rotation * body.inertia_body.asDiagonal() * rotation.transpose();
    if (body.fixed) {
      energy.boundary_work -= (body.force.dot(body.velocity) + body.torque.dot(body.angular_velocity)) * step;
      kinetic += 0.5 * body.mass * body.velocity.squaredNorm() + 0.5 * body.angular_velocity.dot(inertia * body.angular_velocity);
    } else {
      const Vec3 v_old = body.velocity, w_old = body.angular_velocity;
      const Vec3 force = body.force + body.mass * gravity;
      const Vec3 v_new = v_old + force * (step / body.mass);
      const Vec3 w_new = w_old + inertia.inverse() * (body.torque - w_old.cross(inertia * w_old)) * step;
      kinetic += 0.5 * body.mass * v_old.dot(v_new) + 0.5 * w_old.dot(inertia * w_new);
      energy.gravity_work += body.mass * gravity.dot(0.5 * (v_old + v_new)) * step;
      body.velocity = v_new;
      body.angular_velocity = w_new;
    }
    body.position += body.velocity * step;
    const double angle = body.angular_velocity.norm() * step;
    if (angle > 0.0) {
      body.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, body.angular_velocity / body.angular_velocity.norm())) *
                         body.orientation;
      body.orientation.normalize();
    }
    body_rotation_since_build_[b] += angle;
  }
}

}  // namespace demcrete
