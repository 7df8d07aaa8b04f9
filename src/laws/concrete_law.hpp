// Local law of a cohesive concrete link (SPEC 3.1 normal force, 3.2 shear,
// 3.3 moment, 3.5 brittle variant). Plain functions over (link constants,
// LinkHistory, kinematics): no allocation, no virtual call, no lock, so they
// can run per link per step. The equations, signs and every choice are in
// docs/model-laws.md.
//
// Signs (SPEC 3): opening u = D - D_init (> 0 opening), closure delta = -u,
// normal force F > 0 tension, F < 0 compression. Shear and moment are the force
// and moment on the second DE of the link.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.hpp"
#include "laws/concrete_params.hpp"
#include "laws/link_state.hpp"

namespace demcrete {

// Per-link constants of SPEC 3.1-3.3, derived from the two radii, D_init and
// the material. Cheap (one division, a few multiplications, given the
// material factors below): recomputed per link per step rather than stored, so
// a link costs only its history (docs/performance.md).
struct ConcreteLinkConstants {
  double mean_radius;            // m, R_avg = (R_i + R_j)/2
  double section;                // m^2, S_int = pi (R_i^2 + R_j^2)/2
  double normal_stiffness;       // N/m, K_n = E R_avg
  double inverse_normal_stiffness;  // m/N, 1/K_n
  double shear_stiffness;        // N/m, K_s = (ks/kn) K_n
  double rolling_stiffness;      // N m/rad, k_r = beta_r K_s R_avg^2
  // Compression envelope (SPEC 3.1), magnitudes.
  double yield_force;            // N, F_c1 = sigma_c1 S_int (end of AB)
  double yield_closure;          // m, delta1 = F_c1/K_n
  double compaction_closure;     // m, delta2 = eps_c2 D_init, at least delta1
  double compaction_force;       // N, F_c2 = F_c1 + (K_n/zeta1)(delta2 - delta1)
  double hardening1_stiffness;   // N/m, K_n/zeta1 (BC)
  double hardening2_stiffness;   // N/m, K_n/zeta2 (CD)
  double unload_ratio;           // kappa_u: K_u = max(kappa_u K_n, |F_max|/delta_max)
  // Tension (SPEC 3.1), from the plastic origin.
  double tensile_strength;       // N, F_tmax = gamma_t F_c1
  double tensile_opening;        // m, w_t = F_tmax/K_n (end of AE)
  double rupture_opening;        // m, w_r = w_t (1 + zeta)
  double softening_stiffness;    // N/m, K_n/zeta (magnitude of the softening slope)
  // Shear and moment limits (SPEC 3.2, 3.3).
  double shear_cohesion;         // N, C S_int
  double tan_friction;           // tan(phi)
  double moment_limit_ratio;     // eta: |M| <= eta |F| R_avg
  bool brittle;                  // SPEC 3.5: no BC/CD, compression stays on K_n
  bool shear_breaks_link;        // SPEC 3.2: a sliding link loses its cohesion
  bool tension_from_initial;     // tension measured from D_init, not from the plastic origin
};

// The material's share of those constants, with the divisions by the law
// parameters turned into multiplications by reciprocals computed once: an
// engine builds this once per step, so a link's constants cost one division
// (1/K_n). Every user of concrete_link_constants goes through it, so the
// single-link driver, the tests and the engine compute the same bits.
struct ConcreteMaterial {
  double young_pa, ks_over_kn, rolling_stiffness;
  double sigma_c1_pa, eps_c2, inverse_zeta1, inverse_zeta2, unload_ratio;
  double tension_ratio, rupture_factor, inverse_softening;  // rupture_factor = 1 + zeta
  double cohesion_pa, tan_friction, moment_limit;
  bool brittle, shear_breaks_link, contact_hardening, tension_from_initial, contact_moment;
};

// tan_friction = tan(phi) is passed in so that an engine can compute it once
// per material instead of once per link per step.
inline ConcreteMaterial concrete_material(const ConcreteParams& p, double tan_friction) {
  ConcreteMaterial m;
  m.young_pa = p.young_pa;
  m.ks_over_kn = p.ks_over_kn;
  m.rolling_stiffness = p.rolling_stiffness;
  m.sigma_c1_pa = p.sigma_c1_pa;
  m.eps_c2 = p.eps_c2;
  m.inverse_zeta1 = 1.0 / p.zeta1;
  m.inverse_zeta2 = 1.0 / p.zeta2;
  m.unload_ratio = p.unload_ratio;
  m.tension_ratio = p.tension_ratio;
  m.rupture_factor = 1.0 + p.softening;
  m.inverse_softening = 1.0 / p.softening;
  m.cohesion_pa = p.cohesion_pa;
  m.tan_friction = tan_friction;
  m.moment_limit = p.moment_limit;
  m.brittle = p.law == ConcreteLaw::Brittle;
  m.shear_breaks_link = p.shear_breaks_link;
  m.contact_hardening = p.contact_hardening;
  m.tension_from_initial = p.tension_origin == TensionOrigin::Initial;
  m.contact_moment = p.contact_moment;
  return m;
}

inline ConcreteLinkConstants concrete_link_constants(double r1, double r2, double d_init, const ConcreteMaterial& m) {
  ConcreteLinkConstants c;
  c.mean_radius = 0.5 * (r1 + r2);
  c.section = 0.5 * kPi * (r1 * r1 + r2 * r2);
  c.normal_stiffness = m.young_pa * c.mean_radius;
  c.inverse_normal_stiffness = 1.0 / c.normal_stiffness;
  c.shear_stiffness = m.ks_over_kn * c.normal_stiffness;
  c.rolling_stiffness = m.rolling_stiffness * c.shear_stiffness * c.mean_radius * c.mean_radius;
  c.yield_force = m.sigma_c1_pa * c.section;
  c.yield_closure = c.yield_force * c.inverse_normal_stiffness;
  // A calibration with eps_c2 D_init < delta1 would give an empty BC and a
  // negative BC length; clamping keeps the envelope continuous and monotone
  // (BC vanishes, CD starts at B).
  c.compaction_closure = std::max(m.eps_c2 * d_init, c.yield_closure);
  c.hardening1_stiffness = c.normal_stiffness * m.inverse_zeta1;
  c.hardening2_stiffness = c.normal_stiffness * m.inverse_zeta2;
  c.compaction_force = c.yield_force + c.hardening1_stiffness * (c.compaction_closure - c.yield_closure);
  c.unload_ratio = m.unload_ratio;
  c.tensile_strength = m.tension_ratio * c.yield_force;
  c.tensile_opening = c.tensile_strength * c.inverse_normal_stiffness;
  c.rupture_opening = c.tensile_opening * m.rupture_factor;
  c.softening_stiffness = c.normal_stiffness * m.inverse_softening;
  c.shear_cohesion = m.cohesion_pa * c.section;
  c.tan_friction = m.tan_friction;
  c.moment_limit_ratio = m.moment_limit;
  c.brittle = m.brittle;
  c.shear_breaks_link = m.shear_breaks_link;
  c.tension_from_initial = m.tension_from_initial;
  return c;
}

inline ConcreteLinkConstants concrete_link_constants(double r1, double r2, double d_init,
                                                     const ConcreteParams& p, double tan_friction) {
  return concrete_link_constants(r1, r2, d_init, concrete_material(p, tan_friction));
}

inline ConcreteLinkConstants concrete_link_constants(double r1, double r2, double d_init,
                                                     const ConcreteParams& p) {
  return concrete_link_constants(r1, r2, d_init, p, std::tan(deg_to_rad(p.friction_deg)));
}

// |F| on the compression envelope at closure delta >= 0 (SPEC 3.1 table),
// hardening law. The brittle law never calls it past delta1.
inline double compression_envelope(const ConcreteLinkConstants& c, double closure) {
  if (closure <= c.yield_closure) return c.normal_stiffness * closure;                       // AB
  if (closure <= c.compaction_closure)
    return c.yield_force + c.hardening1_stiffness * (closure - c.yield_closure);             // BC
  return c.compaction_force + c.hardening2_stiffness * (closure - c.compaction_closure);     // CD
}

// Slope of the unloading/reloading line from delta_max (SPEC 3.1):
// K_u = max(kappa_u K_n, |F_max|/delta_max), and, from CD, at least CD's own
// slope K_n/zeta2: a softer line would run above the envelope, so that a cycle
// into CD and back would give out more work than it took (docs/model-laws.md).
// Only meaningful once hardened.
inline double unloading_stiffness(const ConcreteLinkConstants& c, double max_closure) {
  const double stiffness = std::max(c.unload_ratio * c.normal_stiffness, compression_envelope(c, max_closure) / max_closure);
  return max_closure > c.compaction_closure ? std::max(stiffness, c.hardening2_stiffness) : stiffness;
}

// delta_p = delta_max - |F_max|/K_u >= 0, the closure left at zero force; 0 for
// a link never past delta1 (h.max_closure == 0 means "never").
inline double plastic_closure(const ConcreteLinkConstants& c, const LinkHistory& h) {
  if (h.max_closure <= 0.0) return 0.0;
  return h.max_closure - compression_envelope(c, h.max_closure) / unloading_stiffness(c, h.max_closure);
}

// Force on the softening line at opening w (from the plastic origin), w_t < w <= w_r.
inline double softening_force(const ConcreteLinkConstants& c, double opening_from_origin) {
  return c.tensile_strength - c.softening_stiffness * (opening_from_origin - c.tensile_opening);
}

// Normal force of SPEC 3.1 (hardening law) or 3.5 (brittle law) at the opening
// u = D - D_init, with the history h updated: h.max_closure = delta_max (largest
// closure reached past delta1), h.max_opening = w_max (largest opening from the
// plastic origin reached past w_t), h.state, h.flags. The force depends only on
// u and the history (not on the increment), so a step of any size lands on the
// path-independent answer. Branch order and states, documented in
// docs/model-laws.md:
//   compression past max(delta1, delta_max)  -> envelope BC/CD, Hardening1/2
//   compression below, hardened before        -> line K_u from delta_max to delta_p, Unloading
//   compression, never hardened               -> AB, Elastic (Softening if it has cracked:
//                                                a closed crack carries compression, SPEC 3.1 choice)
//   tension w = u + delta_p > w_r              -> Broken for good, F = 0
//   tension past max(w_t, w_max)              -> softening line, Softening
//   tension w <= w_max after softening         -> secant to the plastic origin, Softening
//   tension w <= w_t, never softened           -> AE, Elastic (Unloading if hardened before)
inline double concrete_normal_force(const ConcreteLinkConstants& c, LinkHistory& h, double opening) {
  if (h.state == LinkState::Broken) return 0.0;  // SPEC 3.1: broken for good; the engine uses a contact
  const double closure = -opening;

  // Virgin compression past B and past any earlier closure: on BC or CD.
  if (!c.brittle && closure > c.yield_closure && closure >= h.max_closure) {
    h.max_closure = closure;
    h.flags |= kEverHardened;
    h.state = closure > c.compaction_closure ? LinkState::Hardening2 : LinkState::Hardening1;
    return -compression_envelope(c, closure);
  }

  // Below the envelope everything is measured from the plastic origin (SPEC 3.1).
  const double plastic = plastic_closure(c, h);
  const double opening_from_origin = opening + plastic;  // w

  if (opening_from_origin <= 0.0) {
    if (h.max_closure > 0.0) {  // below the envelope after hardening: the K_u line
      h.state = LinkState::Unloading;
      return unloading_stiffness(c, h.max_closure) * opening_from_origin;
    }
    // AB (and the brittle line, unbounded). Tensile damage does not soften
    // compression: the crack closes at w = 0 and the link carries K_n again.
    h.state = (h.flags & kEverSoftened) ? LinkState::Softening : LinkState::Elastic;
    return c.normal_stiffness * opening_from_origin;
  }

  // Tension, from the plastic origin (SPEC 3.1), or from D_init with
  // concrete.tension_origin = "initial": a compacted link is then slack (no
  // force) between its plastic origin and D_init (docs/model-laws.md).
  double w = opening_from_origin;
  if (c.tension_from_initial) {
    if (opening <= 0.0) {
      h.state = LinkState::Unloading;  // only a hardened link gets here
      return 0.0;
    }
    w = opening;
  }
  if (w > c.rupture_opening) {  // past w_r: the force is 0 there, so no jump
    h.state = LinkState::Broken;
    h.flags |= kEverSoftened;
    return 0.0;
  }
  if (w > c.tensile_opening && w >= h.max_opening) {
    h.max_opening = w;
    h.flags |= kEverSoftened;
    h.state = LinkState::Softening;
    return softening_force(c, w);
  }
  if (h.max_opening > 0.0) {  // damaged: secant through the tensile origin and (w_max, F(w_max))
    h.state = LinkState::Softening;
    return softening_force(c, h.max_opening) / h.max_opening * w;
  }
  h.state = h.max_closure > 0.0 ? LinkState::Unloading : LinkState::Elastic;  // AE
  return c.normal_stiffness * w;
}

// Normal force of a frictional contact between concrete DEs (a broken link, or a
// pair that was never linked) with the compaction envelope of SPEC 3.1
// (`concrete.contact_law = "hardening"`; docs/model-laws.md): the compression
// branches of concrete_normal_force measured on the contact's closure g = D_ref
// - D >= 0 from its reference distance D_ref (the constants c are built with
// d_init = D_ref), and no tension: once g falls to its plastic closure delta_p
// the pair is apart (F = 0) and the history stays. h.max_closure is the
// contact's own delta_max, h.state its branch (Elastic on AB, Hardening1/2 on
// the envelope, Unloading on the K_u line), kEverHardened set on the envelope.
inline double concrete_contact_force(const ConcreteLinkConstants& c, LinkHistory& h, double closure) {
  if (!c.brittle && closure > c.yield_closure && closure >= h.max_closure) {
    h.max_closure = closure;
    h.flags |= kEverHardened;
    h.state = closure > c.compaction_closure ? LinkState::Hardening2 : LinkState::Hardening1;
    return -compression_envelope(c, closure);
  }
  if (h.max_closure > 0.0) {
    h.state = LinkState::Unloading;
    const double from_origin = closure - plastic_closure(c, h);
    return from_origin > 0.0 ? -unloading_stiffness(c, h.max_closure) * from_origin : 0.0;
  }
  return closure > 0.0 ? -c.normal_stiffness * closure : 0.0;
}

// Elastic energy (J) of that contact's normal spring at closure g, for a history
// already updated at g: F^2 / (2 K) on its unloading line (K_u, or K_n on AB).
double concrete_contact_stored_energy(const ConcreteLinkConstants& c, const LinkHistory& h, double closure);

// Elastic energy (J) the normal spring would give back if unloaded to zero force
// along its current unloading path, for a history h already updated at opening
// u. Every unloading path of SPEC 3.1 is a straight line through the plastic
// origin (K_u line, AB/AE, softening secant), so it is F w / 2 with
// w = u + delta_p. Plastic dissipation = work done - this. Not a hot function.
double concrete_stored_energy(const ConcreteLinkConstants& c, const LinkHistory& h, double opening);

// Scales v back onto |v| <= limit (limit >= 0) and returns the energy dissipated
// by the slip beyond the limit, limit (|v_trial| - limit)/stiffness: the slip
// (|v_trial| - limit)/stiffness is done against the limit force (SPEC 3.2, 3.3).
inline double scale_to_limit(Vec3& v, double limit, double stiffness) {
  const double magnitude2 = v.squaredNorm();
  if (magnitude2 <= limit * limit) return 0.0;  // the common case needs no square root
  const double magnitude = std::sqrt(magnitude2);
  if (magnitude <= limit) return 0.0;
  const double dissipated = stiffness > 0.0 ? limit * (magnitude - limit) / stiffness : 0.0;
  v *= limit / magnitude;  // magnitude > limit >= 0
  return dissipated;
}

// One increment of an incremental spring with a limit: `spring` (the force or
// moment before the increment) receives `increment` (-K du) and stays within
// |spring| <= limit. Returns the dissipated energy: if the limit has dropped
// below the stored force since the last step (the normal force changed), the
// spring first slips down to it, releasing (|F|^2 - limit^2)/(2K); the slip of
// the increment beyond the limit is then done against the limit. Exact for a
// constant limit and for a limit change alone, so the energy balance closes.
inline double limited_spring_increment(Vec3& spring, const Vec3& increment, double limit, double stiffness) {
  double dissipated = 0.0;
  const double before2 = spring.squaredNorm();
  if (before2 > limit * limit) {
    if (stiffness > 0.0) dissipated += 0.5 * (before2 - limit * limit) / stiffness;
    spring *= limit / std::sqrt(before2);
  }
  spring += increment;
  return dissipated + scale_to_limit(spring, limit, stiffness);
}

// Coulomb limit of a contact without cohesion (SPEC 3.4): |F_s| <= -F tan(phi),
// with F <= 0 the compression-only contact force (0 when separated).
inline double friction_limit(double contact_normal_force, double tan_friction) {
  return std::max(0.0, -contact_normal_force * tan_friction);
}

// What one shear + moment increment did.
struct ShearMomentOutcome {
  double sliding_dissipated = 0.0;  // J, plastic sliding at the limit in this increment
  double moment_dissipated = 0.0;   // J, plastic rotation at the moment limit
  bool slid = false;                // |F_s trial| exceeded F_s,max
  bool cohesion_lost = false;       // slid with shear_breaks_link: the caller must turn the link
                                    // into a contact (state Broken), take the contact's normal
                                    // force, scale the shear with friction_limit/scale_to_limit
                                    // and drop the moment
};

// SPEC 3.2 + 3.3 for a cohesive concrete link. shear (N) and moment (N m) are
// updated in place, already rotated into the current link frame by the caller:
//   F_s <- F_s - K_s du_s    (du_s: tangential displacement increment of the
//                             second DE relative to the first, in the tangent plane)
//   M   <- M   - k_r dtheta  (dtheta = (omega_j - omega_i) dt)
// Mohr-Coulomb: F_s,max = max(0, C S_int - F tan(phi)) with F the current normal
// force (compression raises it). Beyond it: with shear_breaks_link the shear is
// left at its trial value and cohesion_lost is set (the caller scales it to the
// friction limit of the contact it becomes); otherwise it is scaled back to
// F_s,max (plastic sliding, cohesion kept). Moment: |M| <= eta |F| R_avg, scaled back.
inline ShearMomentOutcome concrete_shear_moment(const ConcreteLinkConstants& c, double normal_force,
                                                Vec3& shear, Vec3& moment,
                                                const Vec3& tangential_increment,
                                                const Vec3& rotation_increment) {
  ShearMomentOutcome out;
  const double shear_limit = std::max(0.0, c.shear_cohesion - normal_force * c.tan_friction);
  const Vec3 shear_increment = -c.shear_stiffness * tangential_increment;
  if ((shear + shear_increment).squaredNorm() > shear_limit * shear_limit) {
    out.slid = true;
    if (c.shear_breaks_link) {
      out.cohesion_lost = true;
      shear += shear_increment;  // left at its trial value: the caller scales it to the contact's limit
    } else {
      out.sliding_dissipated = limited_spring_increment(shear, shear_increment, shear_limit, c.shear_stiffness);
    }
  } else {
    shear += shear_increment;
  }
  const double moment_limit = c.moment_limit_ratio * std::abs(normal_force) * c.mean_radius;
  out.moment_dissipated =
      limited_spring_increment(moment, -c.rolling_stiffness * rotation_increment, moment_limit, c.rolling_stiffness);
  return out;
}

// Elastic energy (J) in the shear and rolling springs: |F_s|^2/(2 K_s) + |M|^2/(2 k_r).
double shear_moment_stored_energy(const Vec3& shear, const Vec3& moment, double shear_stiffness,
                                  double rolling_stiffness);

}  // namespace demcrete
