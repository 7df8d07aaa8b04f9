// Local law of a rebar link between consecutive DEs of one bar (SPEC 3.6):
// elastic K_n = E_s R_avg up to |F| = F_y in tension and compression, then
// perfectly plastic (or linear hardening), rupture when the opening passes
// eps_u D_init. Shear and moment elastic up to limits derived from F_y. Plain
// functions, no allocation or virtual call; choices in docs/model-laws.md.
//
// Signs as in concrete_law.hpp: u = D - D_init > 0 opening, F > 0 tension.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/vec.hpp"
#include "laws/steel_params.hpp"
#include "laws/concrete_law.hpp"  // ShearMomentOutcome, scale_to_limit
#include "laws/link_state.hpp"

namespace demcrete {

// Poisson ratio of steel, fixed (not a SPEC 3.8 key): it only sets K_s = G/E K_n.
inline constexpr double kSteelPoisson = 0.3;

struct SteelLinkConstants {
  double mean_radius;          // m, R_avg
  double bar_radius;           // m, r = min(R_i, R_j): the weaker section governs
  double normal_stiffness;     // N/m, K_n = E_s R_avg (SPEC 3.6)
  double shear_stiffness;      // N/m, K_s = K_n / (2 (1 + nu_s)), i.e. G/E of K_n
  double rolling_stiffness;    // N m/rad, k_r = K_n r^2/4 (E I/L over E A/L = I/A = r^2/4)
  double yield_force;          // N, F_y = sigma_y pi r^2
  double hardening_modulus;    // N/m, H = K_n h/(1 - h): back-force slope per unit plastic elongation
  double rupture_opening;      // m, eps_u D_init
  double shear_limit;          // N, F_y/sqrt(3) (von Mises, tau_y = sigma_y/sqrt(3) on pi r^2)
  double moment_limit;         // N m, plastic moment of a solid circle: sigma_y 4 r^3/3
};

inline SteelLinkConstants steel_link_constants(double r1, double r2, double d_init, const SteelParams& p) {
  SteelLinkConstants c;
  c.mean_radius = 0.5 * (r1 + r2);
  c.bar_radius = std::min(r1, r2);
  c.normal_stiffness = p.young_pa * c.mean_radius;
  c.shear_stiffness = c.normal_stiffness / (2.0 * (1.0 + kSteelPoisson));
  c.rolling_stiffness = 0.25 * c.normal_stiffness * c.bar_radius * c.bar_radius;
  const double bar_section = kPi * c.bar_radius * c.bar_radius;
  c.yield_force = p.yield_pa * bar_section;
  // Linear kinematic hardening with tangent h K_n after yield: the back force
  // grows by H per metre of plastic elongation, K_n H/(K_n + H) = h K_n.
  c.hardening_modulus = c.normal_stiffness * p.hardening_ratio / (1.0 - p.hardening_ratio);
  c.rupture_opening = p.rupture_strain * d_init;
  c.shear_limit = c.yield_force / std::sqrt(3.0);
  c.moment_limit = p.yield_pa * 4.0 / 3.0 * c.bar_radius * c.bar_radius * c.bar_radius;
  return c;
}

// Normal force at the opening u, with h updated: h.max_closure holds the
// plastic elongation u_p (signed, m; > 0 lengthened), h.state becomes Plastic
// at the first yield and stays so (Broken overrides). Return mapping from the
// stored u_p, exact in 1D for any increment:
//   F_trial = K_n (u - u_p), xi = F_trial - H u_p,
//   |xi| > F_y: u_p += sign(xi) (|xi| - F_y)/(K_n + H), F = K_n (u - u_p).
// Rupture when u > eps_u D_init: Broken for good, F = 0 (a real jump, from F_y to 0).
inline double steel_normal_force(const SteelLinkConstants& c, LinkHistory& h, double opening) {
  if (h.state == LinkState::Broken) return 0.0;
  if (opening > c.rupture_opening) {
    h.state = LinkState::Broken;
    return 0.0;
  }
  const double trial = c.normal_stiffness * (opening - h.max_closure);
  const double relative = trial - c.hardening_modulus * h.max_closure;
  const double excess = std::abs(relative) - c.yield_force;
  if (excess <= 0.0) return trial;
  h.max_closure += std::copysign(excess / (c.normal_stiffness + c.hardening_modulus), relative);
  h.state = LinkState::Plastic;
  return c.normal_stiffness * (opening - h.max_closure);
}

// Recoverable normal energy (J), F^2/(2 K_n) with F = K_n (u - u_p); the
// energy locked in the hardening back force is not recoverable elastically
// and counts as plastic work. Not a hot function.
double steel_stored_energy(const SteelLinkConstants& c, const LinkHistory& h, double opening);

// Shear and moment of a rebar link: elastic (F_s <- F_s - K_s du_s,
// M <- M - k_r dtheta), scaled back to F_y/sqrt(3) and 4/3 sigma_y r^3
// (perfectly plastic, each limit on its own, no N-V-M interaction). A rebar
// link never loses cohesion in shear: it breaks only by elongation.
inline ShearMomentOutcome steel_shear_moment(const SteelLinkConstants& c, Vec3& shear, Vec3& moment,
                                             const Vec3& tangential_increment,
                                             const Vec3& rotation_increment) {
  ShearMomentOutcome out;
  const Vec3 shear_increment = -c.shear_stiffness * tangential_increment;
  out.slid = (shear + shear_increment).squaredNorm() > c.shear_limit * c.shear_limit;
  out.sliding_dissipated = limited_spring_increment(shear, shear_increment, c.shear_limit, c.shear_stiffness);
  out.moment_dissipated =
      limited_spring_increment(moment, -c.rolling_stiffness * rotation_increment, c.moment_limit, c.rolling_stiffness);
  return out;
}

}  // namespace demcrete
