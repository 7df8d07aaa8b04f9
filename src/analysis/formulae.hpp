// Empirical penetration and perforation formulae used in design (SPEC 8), to
// compare impact runs against: Li & Chen (2003) penetration depth into a thick
// target, and Fullard et al. (1991) ballistic limit velocity of a slab.
// Pure functions of their inputs, SI units throughout. Bad inputs throw
// InputError with file "--<option>" (the CLI option naming the value) and line 0.
#pragma once
#include <optional>
#include <string>

#include "core/params.hpp"

namespace demcrete {

struct LiChenInput {
  double mass_kg = 0.0;
  double velocity_m_s = 0.0;                // striking velocity V0
  double diameter_m = 0.0;
  double fc_pa = 40e6;                      // concrete compressive strength
  double density_kg_m3 = 2400.0;            // concrete density rho_c
  NoseShape nose = NoseShape::Flat;
  std::optional<double> nose_length_m;      // h; unset: from the nose (li_chen_nose_length_m)
  double crh = 3.0;                         // ogive calibre-radius-head psi (ogive only)
};

struct LiChenResult {
  double x_m = 0.0;                         // penetration depth
  double x_over_d = 0.0;
  std::string branch;                       // "shallow" (x/d <= k) or "deep"
  double impact_function_I = 0.0;           // I = M V0^2 / (S d^3 f_c)
  double geometry_function_N = 0.0;         // N = M / (N* rho_c d^3)
  double k = 0.0;                           // 0.707 + h/d
  double S = 0.0;                           // 72 f_c^-0.5, f_c in MPa
  double N_star = 0.0;                      // nose shape factor
  // The seed's appendix Eq. 13 as printed (li_chen_seed_eq13_x_over_d), beside SPEC 8's
  // corrected forms; the seed states it for x/d < 5.
  double seed_eq13_x_over_d = 0.0;
  double seed_eq13_x_m = 0.0;
};

// Li & Chen (2003), SPEC 8. Throws InputError on invalid input.
LiChenResult li_chen_penetration(const LiChenInput& input);

// The pieces of SPEC 8, exposed for tests and for the sweep.
double li_chen_strength_factor_S(double fc_pa);              // 72 (f_c/1 MPa)^-0.5
double li_chen_nose_factor_N_star(NoseShape nose, double crh);
double li_chen_nose_length_m(NoseShape nose, double diameter_m, double crh);
// x/d from the two branches of SPEC 8, valid for x/d <= k and x/d > k
// respectively; both give exactly k at I = pi k / 4, the switch point.
double li_chen_shallow_x_over_d(double impact_I, double geometry_N, double k);
double li_chen_deep_x_over_d(double impact_I, double geometry_N, double k);
// The seed's (the paper's) appendix Eq. 13, its "shallow penetration, x/d < 5" form, as
// printed: x/d = 1.628 ((1 + k pi / 4N) / (1 + I/N) (4k / pi) I)^1.395. SPEC 8 keeps the
// two branches above instead; the sweep plots both (docs/validation.md).
inline constexpr double kLiChenSeedEq13Range = 5.0;  // x/d below which the seed states it
double li_chen_seed_eq13_x_over_d(double impact_I, double geometry_N, double k);

struct FullardInput {
  double mass_kg = 0.0;
  double diameter_m = 0.0;
  double thickness_m = 0.0;                 // slab thickness H0
  double fc_pa = 40e6;
  double density_kg_m3 = 2400.0;
  double reinforcement_pct = 0.0;           // r, % each way each face
};

// Fullard et al. (1991), SPEC 8: ballistic limit (perforation) velocity
//   V_p = 1.3 rho_c^(1/6) f_c^(1/2) (d H0^2 / M)^(2/3) (r + 0.3)^(1/2).
// Throws InputError on invalid input.
double fullard_ballistic_limit_m_s(const FullardInput& input);

// The inverse: the missile mass whose ballistic limit is `velocity_m_s`,
//   M = d H0^2 (1.3 rho_c^(1/6) f_c^(1/2) (r + 0.3)^(1/2) / V)^(3/2).
// input.mass_kg is ignored. Throws InputError on invalid input.
double fullard_mass_at_ballistic_limit_kg(const FullardInput& input, double velocity_m_s);

}  // namespace demcrete
