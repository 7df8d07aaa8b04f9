// The single-link driver (SPEC 7, `demcrete law`): one interaction between two
// DEs, moved by a prescribed history in a fixed frame (normal along x, the
// tangential displacement along y, the rotation about z), updated by
// interaction_step (laws/interaction_step.hpp), the function the engine's force
// loop calls: the same link law, the same rupture into a contact, the same
// energy terms.
#pragma once
#include "laws/concrete_params.hpp"
#include "laws/interaction_step.hpp"
#include "laws/steel_params.hpp"

namespace demcrete {

class LinkDriver {
 public:
  // A cohesive link between DEs of radii r1, r2, at rest at D_init (r1 + r2 when
  // d_init is 0, as link.d_init_m): a concrete link (SPEC 3.1-3.3), or a rebar
  // link with steel_link (SPEC 3.6).
  LinkDriver(const ConcreteParams& concrete, const SteelParams& steel, double r1, double r2, double d_init,
             bool steel_link);

  // What one step gives: F_n (SPEC sign, > 0 tension), the shear force along y
  // and the moment about z on the second DE, and the state as reported (broken
  // for a link that broke: SPEC 3.1).
  struct Row {
    double normal_force, shear, moment;
    LinkState state;
  };
  // One step to centre distance D, tangential displacement s and rotation theta
  // (absolute; the increments are the differences from the last step).
  Row step_to(double distance, double tangential, double rotation);
  // The same with the opening u = D - D_init.
  Row step_opening(double opening, double tangential, double rotation) {
    return step_to(d_init_ + opening, tangential, rotation);
  }

  double d_init() const { return d_init_; }
  const LinkHistory& history() const { return history_; }
  const InteractionEnergy& energy() const { return energy_; }  // summed over the steps

 private:
  InteractionLaw law_;
  double r1_, r2_, d_init_, contact_young_;
  LinkHistory history_;
  Vec3 shear_ = Vec3::Zero(), moment_ = Vec3::Zero();
  double normal_force_ = 0.0;
  double distance_, tangential_ = 0.0, rotation_ = 0.0;
  InteractionEnergy energy_;
};

}  // namespace demcrete
