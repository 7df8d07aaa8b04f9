// The whole update of one interaction between two DEs at one step (SPEC 3.1-3.4,
// 3.6): the law branch of its kind, the rupture of a link into a frictional
// contact, and the energy terms. One plain function, used by the engine's
// general path (core/force_loop.cpp) and by the single-link driver
// (laws/link_driver.hpp, `demcrete law`) alike; the vectorised kernel
// (core/link_kernel.cpp) takes the common branches with the same arithmetic
// (tests/test_link_kernel.cpp), and tests/test_interaction_step.cpp plays one
// history through the driver and through a two-DE engine run.
#pragma once
#include <algorithm>

#include "core/vec.hpp"
#include "laws/concrete_law.hpp"
#include "laws/contact_law.hpp"
#include "laws/link_state.hpp"
#include "laws/steel_law.hpp"

namespace demcrete {

// The law parameters of a step, with the reciprocals the energy terms use.
struct InteractionLaw {
  ConcreteMaterial concrete;  // with tan(phi) of concrete, the friction of every DE pair
  SteelParams steel;          // the rebar law
  // 1/(ks/kn) and 1/beta_r; 0 where the stiffness is 0 (a spring of zero
  // stiffness never holds a force).
  double inverse_ks_over_kn = 0.0;
  double inverse_beta = 0.0;
};

inline InteractionLaw interaction_law(const ConcreteParams& concrete, const SteelParams& steel, double tan_friction) {
  InteractionLaw law;
  law.concrete = concrete_material(concrete, tan_friction);
  law.steel = steel;
  law.inverse_ks_over_kn = concrete.ks_over_kn > 0.0 ? 1.0 / concrete.ks_over_kn : 0.0;
  law.inverse_beta = concrete.rolling_stiffness > 0.0 ? 1.0 / concrete.rolling_stiffness : 0.0;
  return law;
}

// What the step sees of the two DEs: the centre distance now and at the last
// evaluation, the increments since then, the radii, and the E of the K_n = E
// R_avg of a contact (the concrete's; the steel's between two steel DEs).
struct InteractionKinematics {
  double distance = 0.0;       // m, D
  double distance_prev = 0.0;  // m, D at the last evaluation (energy terms only)
  Vec3 tangential_increment = Vec3::Zero();  // m, du_s of j relative to i at the contact point
  Vec3 rotation_increment = Vec3::Zero();    // rad, (w_j - w_i) dt
  double radius_i = 0.0, radius_j = 0.0;     // m
  double contact_young = 0.0;                // Pa
};

// The energy terms of a step (J, SPEC 6), added to in a fixed order: the force
// loop sums them per block of DEs, the driver per row.
struct InteractionEnergy {
  double friction = 0.0;  // Coulomb sliding, and the shear released by contacts that part
  double plastic = 0.0;   // link and contact plasticity (normal, moment, sliding of a cohesive link kept)
  double rupture = 0.0;   // energy a link held when it broke, less what its contact took over
  double stored = 0.0;    // elastic energy at this step's positions
};

// Reference distance of a frictional contact: the distance at which it starts to
// carry force before any compaction of its own. A pair never linked touches at
// R_i + R_j; a broken link at the distance set when it broke (its d_init), or R_i
// + R_j if that is nearer.
inline double contact_reference(const LinkHistory& h, double ri, double rj) {
  const double geometric = ri + rj;
  if (!(h.flags & (kWasCohesive | kWasSteel))) return geometric;
  const double d_init = h.d_init;  // a copy: LinkHistory is packed, std::min would bind a misaligned reference
  return std::min(geometric, d_init);
}

// delta_p of an interaction (0 unless it is or was a hardened concrete link).
// A contact's is measured with the constants of its reference distance.
inline double interaction_plastic_closure(const ConcreteMaterial& m, const LinkHistory& h, double ri, double rj) {
  if (h.kind == InteractionKind::SteelLink || h.max_closure <= 0.0) return 0.0;
  const double reference = h.kind == InteractionKind::Contact ? contact_reference(h, ri, rj) : h.d_init;
  return plastic_closure(concrete_link_constants(ri, rj, reference, m), h);
}

// Zero-force distance of a link that breaks, and from then on the reference
// distance of the contact it becomes (its d_init): where it carried no force,
// D_init - delta_p, or R_i + R_j if that is nearer (SPEC 3.4 measures the
// overlap geometrically; a pair that was linked with an initial overlap, or that
// was compacted, would otherwise be pushed apart by K_n * overlap the moment it
// breaks: docs/model.md). delta_p is the one interaction_plastic_closure gives
// once the link is a contact: with the constants of min(R_i + R_j, D_init).
inline double link_zero_force_distance(const LinkHistory& h, double ri, double rj, double plastic_closure) {
  return std::min(ri + rj, h.d_init - plastic_closure);
}

// One step of interaction h: shear (N) and moment (N m), the force and moment on
// the second DE, come in as stored and already turned into the current frame;
// normal_force comes in as the last step's F and leaves as this step's (SPEC
// sign, > 0 tension). Updates h (a link that breaks becomes a Contact with its
// own history, SPEC 3.1, 3.2, 3.4) and adds this step's terms to `energy`.
// Returns false for a contact apart (F = 0, its shear and moment released): it
// exerts nothing on either DE; otherwise the force on the second DE is
// -F n + F_s and the moment M.
bool interaction_step(const InteractionLaw& law, const InteractionKinematics& q, LinkHistory& h, Vec3& shear,
                      Vec3& moment, double& normal_force, InteractionEnergy& energy);

}  // namespace demcrete
