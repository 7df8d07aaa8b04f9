#include "laws/link_driver.hpp"

#include <cmath>

namespace demcrete {

LinkDriver::LinkDriver(const ConcreteParams& concrete, const SteelParams& steel, double r1, double r2,
                       double d_init, bool steel_link)
    : law_(interaction_law(concrete, steel, std::tan(deg_to_rad(concrete.friction_deg)))),
      r1_(r1),
      r2_(r2),
      d_init_(d_init > 0.0 ? d_init : r1 + r2),
      // The contact a broken link becomes: K_n = E R_avg with the E of its pair
      // (SPEC 3.4): the steel's between the two DEs of a rebar link.
      contact_young_(steel_link ? steel.young_pa : concrete.young_pa),
      distance_(d_init_) {
  history_.d_init = d_init_;
  history_.flags = steel_link ? kWasSteel : kWasCohesive;
  history_.kind = steel_link ? InteractionKind::SteelLink : InteractionKind::ConcreteLink;
}

LinkDriver::Row LinkDriver::step_to(double distance, double tangential, double rotation) {
  InteractionKinematics q;
  q.distance = distance;
  q.distance_prev = distance_;
  q.tangential_increment = (tangential - tangential_) * Vec3::UnitY();
  q.rotation_increment = (rotation - rotation_) * Vec3::UnitZ();
  q.radius_i = r1_;
  q.radius_j = r2_;
  q.contact_young = contact_young_;
  // The frame is fixed: the stored shear and moment need no turning.
  interaction_step(law_, q, history_, shear_, moment_, normal_force_, energy_);
  distance_ = distance;
  tangential_ = tangential;
  rotation_ = rotation;
  return {normal_force_, shear_.y(), moment_.z(), reported_state(history_)};
}

}  // namespace demcrete
