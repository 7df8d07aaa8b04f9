#include "laws/steel_law.hpp"

namespace demcrete {

double steel_stored_energy(const SteelLinkConstants& c, const LinkHistory& h, double opening) {
  if (h.state == LinkState::Broken) return 0.0;
  // The force of the updated history: u_p is already the one of this opening.
  const double force = c.normal_stiffness * (opening - h.max_closure);
  return 0.5 * force * force / c.normal_stiffness;
}

}  // namespace demcrete
