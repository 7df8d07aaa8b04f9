// Contacts of the DEs with the walls and rigid bodies (SPEC 3.7): their lists,
// rebuilt when a wall or body has moved by the skin, and their forces, one
// contact at a time (the gather adds them in list order: core/force_loop.cpp).
#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "laws/concrete_law.hpp"
#include "laws/contact_law.hpp"

namespace demcrete {

bool Simulation::needs_body_rebuild() const {
  // A wall or body moving needs only its own contact list rebuilt (an impact's
  // missile moves its skin in a few steps; the DE pairs keep theirs much longer).
  for (std::size_t w = 0; w < walls.size(); ++w)
    if ((walls[w].point - wall_point_at_build_[w]).norm() + max_displacement_bodies_ > skin_) return true;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double moved = (bodies[b].position - body_position_at_build_[b]).norm() +
                         body_rotation_since_build_[b] * bodies[b].extent();
    if (moved + max_displacement_bodies_ > skin_) return true;
  }
  return false;
}

void Simulation::mark_body_build() {
  body_position_at_build_.resize(bodies.size());
  body_rotation_since_build_.assign(bodies.size(), 0.0);
  for (std::size_t b = 0; b < bodies.size(); ++b) body_position_at_build_[b] = bodies[b].position;
  wall_point_at_build_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_point_at_build_[w] = walls[w].point;
  max_displacement_bodies_ = 0.0;
}

void Simulation::rebuild_body_contacts() {
  // Candidates: DEs within their radius plus the skin of a wall or body; the
  // shear history of contacts that persist is carried over. On several ranks
  // each lists those of its own DEs, which it holds up to date, and every rank
  // gets every rank's (core/ghost_layer.cpp).
  std::vector<BodyContact> next;
  const bool by_share = ranks_current();
  const std::size_t lo = by_share ? rank_begin() : 0, hi = by_share ? rank_end() : particles.size();
  const Index n_walls = static_cast<Index>(walls.size());
  auto carry = [&](Index body, Index p) {
    BodyContact bc;
    bc.body = body;
    bc.particle = p;
    auto it = std::lower_bound(body_contacts.begin(), body_contacts.end(), bc, [](const BodyContact& x, const BodyContact& y) {
      return x.body != y.body ? x.body < y.body : x.particle < y.particle;
    });
    if (it != body_contacts.end() && it->body == body && it->particle == p) {
      bc.shear = it->shear;
      bc.max_closure = it->max_closure;
      bc.state = it->state;
      bc.normal_force = it->normal_force;
      bc.overlap = it->overlap;
    }
    next.push_back(bc);
  };
  for (Index w = 0; w < n_walls; ++w)
    for (std::size_t p = lo; p < hi; ++p)
      if (walls[w].distance(particles.position[p]) < particles.radius[p] + skin_) carry(w, static_cast<Index>(p));
  for (Index b = 0; b < bodies.size(); ++b)
    for (std::size_t p = lo; p < hi; ++p) {
      Vec3 normal;
      if (bodies[b].signed_distance(particles.position[p], normal) < particles.radius[p] + skin_)
        carry(n_walls + b, static_cast<Index>(p));
    }
  if (by_share) gather_body_contacts(next);
  body_contacts = std::move(next);
}

void Simulation::compute_body_contact_forces() {
  const ParticleStore& P = particles;
  const ConcreteMaterial concrete = concrete_material(params.concrete, tan_friction_);
  const std::size_t n_walls = walls.size();
  const double ks_over_kn = params.concrete.ks_over_kn;
  const double step = first_evaluation_ ? 0.0 : dt;
  const long n = static_cast<long>(body_contacts.size());
  // On several ranks, the contacts of this rank's DEs (share_body_contacts gives
  // every rank the others').
  const std::size_t own_begin = rank_begin(), own_end = rank_end();
#pragma omp parallel for schedule(static)
  for (long c = 0; c < n; ++c) {
    BodyContact& bc = body_contacts[c];
    const Index p = bc.particle;
    if (p < own_begin || p >= own_end) continue;
    const double radius = P.radius[p];
    double distance;
    Vec3 normal;  // from the body to the DE
    Vec3 body_velocity_at_point;
    double tan_friction;
    Vec3 contact_point;
    if (bc.body < n_walls) {
      const Wall& w = walls[bc.body];
      distance = w.distance(P.position[p]);
      normal = w.normal;
      contact_point = P.position[p] - normal * distance;
      body_velocity_at_point = w.velocity;
      tan_friction = w.tan_friction;
    } else {
      const RigidBody& b = bodies[bc.body - n_walls];
      distance = b.signed_distance(P.position[p], normal);
      contact_point = P.position[p] - normal * distance;
      body_velocity_at_point = b.velocity + b.angular_velocity.cross(contact_point - b.position);
      tan_friction = b.tan_friction;
    }
    const double overlap = radius - distance;
    const double overlap_prev = bc.overlap, force_prev = bc.normal_force;
    bc.overlap = overlap;
    bc.dissipated = 0.0;
    bc.plastic = 0.0;
    bc.stored = 0.0;
    // SPEC 3.7: K_n = E * R of the DE, E of concrete.
    const double kn = params.concrete.young_pa * radius;
    // With missile.contact_hardening, a concrete DE against the missile compacts
    // on the concrete's envelope, as against a steel DE of its own size: R_avg = R,
    // S_int = pi R^2, D_init = 2 R (K_n = E R as above).
    const bool hardening = bc.body >= n_walls && params.missile.contact_hardening &&
                           P.material[p] == Material::Concrete && params.concrete.law == ConcreteLaw::Hardening;
    double normal_force = overlap > 0.0 ? -kn * overlap : 0.0;
    if (hardening) {
      const ConcreteLinkConstants c = concrete_link_constants(radius, radius, 2.0 * radius, concrete);
      LinkHistory h;
      h.max_closure = bc.max_closure;
      h.state = bc.state;
      const LinkHistory before = h;
      const double stored_before = concrete_contact_stored_energy(c, before, overlap_prev);
      normal_force = concrete_contact_force(c, h, overlap);
      bc.stored = concrete_contact_stored_energy(c, h, overlap);
      bc.plastic = 0.5 * (force_prev + normal_force) * (overlap_prev - overlap) - (bc.stored - stored_before);
      bc.max_closure = h.max_closure;
      bc.state = h.state;
    }
    if (normal_force == 0.0) {
      // Separated: the shear spring slips away (friction, as for DE contacts).
      if (ks_over_kn > 0.0) bc.dissipated = 0.5 * bc.shear.squaredNorm() / (ks_over_kn * kn);
      bc.shear.setZero();
      bc.normal_force = 0.0;
      bc.force_on_particle.setZero();
      bc.torque_on_particle.setZero();
      continue;
    }
    // The normal may turn (missile edges): keep the shear in the tangent plane, same length.
    const double magnitude = bc.shear.norm();
    bc.shear -= bc.shear.dot(normal) * normal;
    const double projected = bc.shear.norm();
    if (projected > 0.0) bc.shear *= magnitude / projected;
    const Vec3 arm = -normal * (radius - 0.5 * overlap);
    const Vec3 v_rel = (P.velocity[p] + P.angular_velocity[p].cross(arm)) - body_velocity_at_point;
    const Vec3 tangential_increment = (v_rel - v_rel.dot(normal) * normal) * step;
    bc.dissipated = coulomb_shear(normal_force, bc.shear, tangential_increment, ks_over_kn * kn, tan_friction);
    bc.normal_force = normal_force;
    if (!hardening) bc.stored = 0.5 * kn * overlap * overlap;
    if (ks_over_kn > 0.0) bc.stored += 0.5 * bc.shear.squaredNorm() / (ks_over_kn * kn);
    bc.contact_point = contact_point;
    bc.force_on_particle = -normal_force * normal + bc.shear;
    bc.torque_on_particle = arm.cross(bc.force_on_particle);
  }
}

}  // namespace demcrete
