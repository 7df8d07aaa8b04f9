#include "laws/interaction_step.hpp"

#include <cassert>
#include <cmath>

namespace demcrete {
namespace {

// A concrete contact on (or after) the compaction envelope (concrete.contact_hardening,
// docs/model-laws.md): concrete_contact_force on its closure from its reference distance.
bool compacting_contact_step(const InteractionLaw& law, const InteractionKinematics& q, LinkHistory& h, Vec3& shear,
                             Vec3& moment, double& stored_normal_force, InteractionEnergy& energy) {
  const ConcreteMaterial& concrete = law.concrete;
  const double ri = q.radius_i, rj = q.radius_j;
  const ConcreteLinkConstants c = concrete_link_constants(ri, rj, contact_reference(h, ri, rj), concrete);
  const double reference = contact_reference(h, ri, rj);
  const double closure = reference - q.distance, closure_prev = reference - q.distance_prev;
  const LinkHistory before = h;
  const double stored_before = concrete_contact_stored_energy(c, before, closure_prev);
  const double normal_force = concrete_contact_force(c, h, closure);
  const double inverse_ks = c.inverse_normal_stiffness * law.inverse_ks_over_kn;
  const double kr = concrete.contact_moment ? c.rolling_stiffness : 0.0;
  const double normal_work = 0.5 * (stored_normal_force + normal_force) * (closure_prev - closure);
  const double stored_after = concrete_contact_stored_energy(c, h, closure);
  energy.plastic += normal_work - (stored_after - stored_before);
  stored_normal_force = normal_force;
  if (normal_force == 0.0) {  // apart from its plastic origin: the shear (and moment) slip away
    energy.friction += 0.5 * shear.squaredNorm() * inverse_ks;
    if (kr > 0.0) energy.friction += 0.5 * moment.squaredNorm() / kr;
    shear.setZero();
    moment.setZero();
    return false;
  }
  energy.friction += coulomb_shear(normal_force, shear, q.tangential_increment, c.shear_stiffness, concrete.tan_friction);
  if (concrete.contact_moment)
    energy.friction += limited_spring_increment(moment, -kr * q.rotation_increment,
                                                c.moment_limit_ratio * std::abs(normal_force) * c.mean_radius, kr);
  energy.stored += stored_after + 0.5 * shear.squaredNorm() * inverse_ks +
                   (kr > 0.0 ? 0.5 * moment.squaredNorm() / kr : 0.0);
  return true;
}

// Any other contact (SPEC 3.4): F = -K_n g on the overlap g from its zero-force
// distance, Coulomb friction, and the moment of concrete.contact_moment. The
// engine's vectorised kernel takes these (kSimpleContact, kSeparatedContact
// lanes, core/link_kernel.cpp) with the same formulas.
bool frictional_contact_step(const InteractionLaw& law, const InteractionKinematics& q, const LinkHistory& h,
                             Vec3& shear, Vec3& moment, double& stored_normal_force, InteractionEnergy& energy) {
  const ConcreteMaterial& m = law.concrete;
  const double ri = q.radius_i, rj = q.radius_j;
  const double kn = q.contact_young * 0.5 * (ri + rj);  // contact_kn's arithmetic (SPEC 3.4)
  const double ks = m.ks_over_kn * kn;
  const double mean_radius = 0.5 * (ri + rj);
  const double kr = m.contact_moment ? m.rolling_stiffness * ks * mean_radius * mean_radius : 0.0;
  const double touch = contact_reference(h, ri, rj);
  if (q.distance >= touch) {  // apart: the stored shear (and moment) slip away
    if (shear.squaredNorm() > 0.0 && m.ks_over_kn > 0.0) energy.friction += 0.5 * shear.squaredNorm() / ks;
    if (moment.squaredNorm() > 0.0 && kr > 0.0) energy.friction += 0.5 * moment.squaredNorm() / kr;
    shear.setZero();
    moment.setZero();
    stored_normal_force = 0.0;
    return false;
  }
  const double overlap = touch - q.distance;
  const ContactOutcome out = frictional_contact(overlap, shear, q.tangential_increment, kn, ks, m.tan_friction);
  energy.friction += out.dissipated;
  if (m.contact_moment)
    energy.friction += limited_spring_increment(moment, -kr * q.rotation_increment,
                                                m.moment_limit * std::abs(out.normal_force) * mean_radius, kr);
  energy.stored += 0.5 * kn * overlap * overlap + (ks > 0.0 ? 0.5 * shear.squaredNorm() / ks : 0.0) +
                   (kr > 0.0 ? 0.5 * moment.squaredNorm() / kr : 0.0);
  stored_normal_force = out.normal_force;
  return true;
}

}  // namespace

bool interaction_step(const InteractionLaw& law, const InteractionKinematics& q, LinkHistory& h, Vec3& shear,
                      Vec3& moment, double& stored_normal_force, InteractionEnergy& energy) {
  const ConcreteMaterial& concrete = law.concrete;
  const double ri = q.radius_i, rj = q.radius_j;
  const double distance = q.distance, distance_prev = q.distance_prev;
  InteractionKind kind = h.kind;
  if (kind == InteractionKind::Contact) {
    // A contact that has compacted, or that the concrete's compaction envelope
    // applies to (two DEs with the concrete's E); every other one is elastic.
    const bool compacts = concrete.contact_hardening && !concrete.brittle && q.contact_young == concrete.young_pa;
    if (h.max_closure > 0.0 || compacts)
      return compacting_contact_step(law, q, h, shear, moment, stored_normal_force, energy);
    return frictional_contact_step(law, q, h, shear, moment, stored_normal_force, energy);
  }
  // A link (a concrete link with a history or leaving AB/AE, a rebar link that
  // yields or breaks, on the engine's general path).
  assert(kind == InteractionKind::ConcreteLink || kind == InteractionKind::SteelLink);
  const Vec3& tangential_increment = q.tangential_increment;
  const Vec3& rotation_increment = q.rotation_increment;
  double normal_force = 0.0;
  const double opening = distance - h.d_init, opening_prev = distance_prev - h.d_init;
  const double force_prev = stored_normal_force;
  const LinkHistory before = h;
  double kn, inverse_ks, inverse_kr, stored_before, stored_after;
  bool broke;
  ShearMomentOutcome sm;
  // A virgin link on AB/AE before and after the step stores K_n w^2/2: the
  // energy of the links leaving it skips the general energy function.
  const bool virgin = kind == InteractionKind::ConcreteLink && before.state == LinkState::Elastic &&
                      before.max_closure == 0.0 && before.max_opening == 0.0;
  if (kind == InteractionKind::ConcreteLink) {
    const ConcreteLinkConstants c = concrete_link_constants(ri, rj, h.d_init, concrete);
    kn = c.normal_stiffness;
    inverse_ks = c.inverse_normal_stiffness * law.inverse_ks_over_kn;
    // 1/k_r = (1/K_s) (1/beta_r) (E/K_n)^2, as R_avg = K_n/E.
    const double inverse_mean_radius = concrete.young_pa * c.inverse_normal_stiffness;
    inverse_kr = inverse_ks * law.inverse_beta * inverse_mean_radius * inverse_mean_radius;
    stored_before = virgin ? 0.5 * c.normal_stiffness * opening_prev * opening_prev
                           : concrete_stored_energy(c, before, opening_prev);
    normal_force = concrete_normal_force(c, h, opening);
    broke = h.state == LinkState::Broken;
    if (!broke) {
      sm = concrete_shear_moment(c, normal_force, shear, moment, tangential_increment, rotation_increment);
      if (sm.cohesion_lost) {
        h.state = LinkState::Broken;  // SPEC 3.2 choice: sliding ends the cohesion
        broke = true;
      }
    }
    const bool still_virgin = virgin && h.state == LinkState::Elastic && h.max_closure == 0.0 && h.max_opening == 0.0;
    stored_after = broke ? 0.0
                   : still_virgin ? 0.5 * c.normal_stiffness * opening * opening
                                  : concrete_stored_energy(c, h, opening);
  } else {
    const SteelLinkConstants c = steel_link_constants(ri, rj, h.d_init, law.steel);
    kn = c.normal_stiffness;
    inverse_ks = 1.0 / c.shear_stiffness;
    inverse_kr = c.rolling_stiffness > 0.0 ? 1.0 / c.rolling_stiffness : 0.0;
    stored_before = steel_stored_energy(c, before, opening_prev);
    normal_force = steel_normal_force(c, h, opening);
    broke = h.state == LinkState::Broken;
    if (!broke) sm = steel_shear_moment(c, shear, moment, tangential_increment, rotation_increment);
    stored_after = broke ? 0.0 : steel_stored_energy(c, h, opening);
  }
  // Normal spring: work done on it (trapezoid, exact on each linear branch)
  // minus the change of its recoverable energy is what plasticity took.
  const double normal_work = 0.5 * (force_prev + normal_force) * (opening - opening_prev);
  const double normal_dissipated = normal_work - (stored_after - stored_before);
  if (!broke) {
    energy.friction += sm.sliding_dissipated;
    energy.plastic += normal_dissipated + sm.moment_dissipated;
    energy.stored += stored_after + 0.5 * shear.squaredNorm() * inverse_ks + 0.5 * moment.squaredNorm() * inverse_kr;
  } else {
    // Rupture: the energy the link held is released, and the pair becomes a
    // frictional contact (SPEC 3.1, 3.2, 3.4) from this step on.
    energy.rupture += normal_dissipated;
    h.kind = kind = InteractionKind::Contact;
    energy.rupture += 0.5 * moment.squaredNorm() * inverse_kr;
    moment.setZero();
    // The contact it becomes has its own history, measured from the distance
    // at which the link carried no force.
    const double touch = link_zero_force_distance(
        h, ri, rj, (h.flags & kWasCohesive) ? interaction_plastic_closure(concrete, h, ri, rj) : 0.0);
    if (sm.cohesion_lost) h.flags |= kBrokeInShear;
    h.d_init = touch;
    h.max_closure = 0.0;
    h.max_opening = 0.0;
    h.state = LinkState::Elastic;
    double contact_stored = 0.0;  // the normal spring's energy the contact takes over
    if (concrete.contact_hardening && (h.flags & kWasCohesive)) {
      const ConcreteLinkConstants c = concrete_link_constants(ri, rj, touch, concrete);
      normal_force = concrete_contact_force(c, h, touch - distance);
      contact_stored = concrete_contact_stored_energy(c, h, touch - distance);
    } else {
      normal_force = distance < touch ? -kn * (touch - distance) : 0.0;
      if (distance < touch) contact_stored = 0.5 * kn * (touch - distance) * (touch - distance);
    }
    const double limit = friction_limit(normal_force, concrete.tan_friction);
    const double shear_energy = 0.5 * shear.squaredNorm() * inverse_ks;
    const double magnitude = shear.norm();
    if (magnitude > limit) shear *= limit / magnitude;
    energy.rupture += shear_energy - 0.5 * shear.squaredNorm() * inverse_ks;
    // A link that breaks in compression hands part of its energy to the contact
    // it becomes: only the rest is released.
    if (normal_force < 0.0) {
      energy.rupture -= contact_stored;
      energy.stored += contact_stored + 0.5 * shear.squaredNorm() * inverse_ks;
    }
  }
  stored_normal_force = normal_force;
  return true;
}

}  // namespace demcrete
