// The stability estimate of the time step (SPEC 2): a Gershgorin bound on the
// stiffness of every link, contact and wall or body contact.
#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/comm.hpp"
#include "laws/concrete_law.hpp"
#include "laws/steel_law.hpp"

namespace demcrete {

double Simulation::estimate_critical_dt(double contact_margin) const {
  // Gershgorin bound on the largest eigenvalue of M^-1/2 K M^-1/2 (translation
  // and rotation), with every link at its stiffest state (SPEC 2), every current
  // neighbour pair within contact_margin of touching as a contact, and at least
  // one contact per DE with a DE of its own size. Leapfrog is stable for
  // dt < 2 / sqrt(lambda_max).
  const ParticleStore& P = particles;
  const std::size_t n = P.size();
  if (n == 0) return 1.0;
  const double ks_over_kn = params.concrete.ks_over_kn;
  const double stiffest = params.concrete.law == ConcreteLaw::Hardening ? std::max(1.0, 1.0 / params.concrete.zeta2) : 1.0;
  // Contacts that compact reach K_n / zeta2 on CD too.
  const double contact_stiffest = params.concrete.contact_hardening ? stiffest : 1.0;
  const double body_stiffest = params.missile.contact_hardening ? stiffest : 1.0;
  std::vector<double> lambda_translation(n, 0.0), lambda_rotation(n, 0.0);
  auto add_pair = [&](Index i, Index j, double kn, double ks, double kr) {
    const double mi = P.mass[i], mj = P.mass[j], Ii = P.inertia(i), Ij = P.inertia(j);
    const double ri = P.radius[i], rj = P.radius[j];
    const double k = std::max(kn, ks);
    lambda_translation[i] += k / mi + k / std::sqrt(mi * mj) + ks * ri / std::sqrt(mi * Ii) + ks * rj / std::sqrt(mi * Ij);
    lambda_translation[j] += k / mj + k / std::sqrt(mi * mj) + ks * rj / std::sqrt(mj * Ij) + ks * ri / std::sqrt(mj * Ii);
    lambda_rotation[i] += (ks * ri * ri + kr) / Ii + (ks * ri * rj + kr) / std::sqrt(Ii * Ij) + ks * ri / std::sqrt(Ii * mi) + ks * ri / std::sqrt(Ii * mj);
    lambda_rotation[j] += (ks * rj * rj + kr) / Ij + (ks * ri * rj + kr) / std::sqrt(Ii * Ij) + ks * rj / std::sqrt(Ij * mj) + ks * rj / std::sqrt(Ij * mi);
  };
  for (std::size_t k = 0; k < interactions.size(); ++k) {
    const Index i = interactions.first[k], j = interactions.second[k];
    const double d_init = interactions.history[k].d_init;
    switch (interactions.history[k].kind) {
      case InteractionKind::Contact:
        if ((P.position[j] - P.position[i]).norm() >= P.radius[i] + P.radius[j] + contact_margin) break;
        add_pair(i, j, contact_stiffest * contact_kn(i, j), ks_over_kn * contact_kn(i, j), 0.0);
        break;
      case InteractionKind::ConcreteLink: {
        const ConcreteLinkConstants c = concrete_link_constants(P.radius[i], P.radius[j], d_init, params.concrete, tan_friction_);
        add_pair(i, j, stiffest * c.normal_stiffness, c.shear_stiffness, c.rolling_stiffness);
        break;
      }
      case InteractionKind::SteelLink: {
        const SteelLinkConstants c = steel_link_constants(P.radius[i], P.radius[j], d_init, params.steel);
        add_pair(i, j, c.normal_stiffness, c.shear_stiffness, c.rolling_stiffness);
        break;
      }
    }
  }
  // On several ranks each rank's own DEs, all of whose interactions it holds (its
  // own and its ghosts, in store order: the same sums), then the largest of all.
  const auto [own_begin, own_end] = own_des();
  double lambda_max = 0.0;
  for (std::size_t p = own_begin; p < own_end; ++p) {
    const double kn = params.concrete.young_pa * P.radius[p];
    const double ks = ks_over_kn * kn;
    const double m = P.mass[p], I = P.inertia(p), r = P.radius[p];
    // One contact with a DE of the same size (for DEs with no neighbour yet), and
    // the wall and body contacts (K_n = E R, immovable partner).
    const double own_t = 2.0 * std::max(contact_stiffest * kn, ks) / m + 2.0 * ks * r / std::sqrt(m * I);
    const double own_r = 2.0 * ks * r * r / I + 2.0 * ks * r / std::sqrt(I * m);
    const double wall_t = std::max(body_stiffest * kn, ks) / m + ks * r / std::sqrt(m * I);
    const double wall_r = ks * r * r / I + ks * r / std::sqrt(I * m);
    lambda_max = std::max({lambda_max, lambda_translation[p] + wall_t, lambda_rotation[p] + wall_r, own_t, own_r});
  }
  return 2.0 / std::sqrt(comm::max_over_ranks(lambda_max));
}

}  // namespace demcrete
