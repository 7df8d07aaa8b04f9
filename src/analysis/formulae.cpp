#include "analysis/formulae.hpp"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"
#include "io/input_bounds.hpp"

namespace demcrete {
namespace {

std::string format_value(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// Values are named after the CLI option that sets them (SPEC 7), line 0. The
// upper bounds are those of a scenario (io/input_bounds.hpp).
void require_positive(double value, const char* option, const char* what, const char* unit, double hi) {
  if (!(value > 0.0) || !(value <= hi)) {
    throw InputError(std::string("--") + option, 0,
                     std::string(what) + " must be a number in (0, " + format_value(hi) + "] (in " + unit +
                         "), got " + format_value(value));
  }
}

void require_non_negative(double value, const char* option, const char* what,
                          const char* unit, double hi) {
  if (!(value >= 0.0) || !(value <= hi)) {
    throw InputError(std::string("--") + option, 0,
                     std::string(what) + " must be a number in [0, " + format_value(hi) + "] (in " + unit +
                         "), got " + format_value(value));
  }
}

void require_ogive_crh(double crh) {
  if (!(crh >= 0.5) || !(crh <= bounds::kMaxFactor)) {
    throw InputError("--crh", 0,
                     "ogive calibre-radius-head must be a number in [0.5, " + format_value(bounds::kMaxFactor) +
                         "] (0.5 is a hemisphere), got " + format_value(crh));
  }
}

void validate(const LiChenInput& in) {
  require_positive(in.mass_kg, "mass_kg", "missile mass", "kg", bounds::kMaxMass_kg);
  require_positive(in.velocity_m_s, "velocity_m_s", "striking velocity", "m/s", bounds::kMaxSpeed_m_s);
  require_positive(in.diameter_m, "diameter_m", "missile diameter", "m", bounds::kMaxLength_m);
  require_positive(in.fc_pa, "fc_pa", "concrete compressive strength", "Pa", bounds::kMaxModulus_pa);
  require_positive(in.density_kg_m3, "density_kg_m3", "concrete density", "kg/m^3", bounds::kMaxDensity_kg_m3);
  if (in.nose == NoseShape::Ogive) require_ogive_crh(in.crh);
  if (in.nose_length_m) {
    require_non_negative(*in.nose_length_m, "nose_length_m", "nose length", "m", bounds::kMaxLength_m);
  }
}

void validate_target(const FullardInput& in) {
  require_positive(in.diameter_m, "diameter_m", "missile diameter", "m", bounds::kMaxLength_m);
  require_positive(in.thickness_m, "thickness_m", "slab thickness", "m", bounds::kMaxLength_m);
  require_positive(in.fc_pa, "fc_pa", "concrete compressive strength", "Pa", bounds::kMaxModulus_pa);
  require_positive(in.density_kg_m3, "density_kg_m3", "concrete density", "kg/m^3", bounds::kMaxDensity_kg_m3);
  require_non_negative(in.reinforcement_pct, "reinforcement_pct",
                       "reinforcement ratio (% each way each face)", "%", 100.0);
}

// 1.3 rho_c^(1/6) f_c^(1/2) (r + 0.3)^(1/2): V_p = C (d H0^2 / M)^(2/3), SPEC 8.
double fullard_coefficient(const FullardInput& in) {
  return 1.3 * std::pow(in.density_kg_m3, 1.0 / 6.0) * std::sqrt(in.fc_pa) *
         std::sqrt(in.reinforcement_pct + 0.3);
}

}  // namespace

double li_chen_strength_factor_S(double fc_pa) {
  return 72.0 / std::sqrt(fc_pa / 1e6);  // f_c in MPa inside S only (SPEC 8)
}

double li_chen_nose_factor_N_star(NoseShape nose, double crh) {
  switch (nose) {
    case NoseShape::Flat: return 1.0;
    case NoseShape::Hemispherical: return 0.5;
    case NoseShape::Ogive: return 1.0 / (3.0 * crh) - 1.0 / (24.0 * crh * crh);
  }
  assert(false && "unknown nose shape");
  return 1.0;
}

double li_chen_nose_length_m(NoseShape nose, double diameter_m, double crh) {
  switch (nose) {
    case NoseShape::Flat: return 0.0;
    case NoseShape::Hemispherical: return 0.5 * diameter_m;
    case NoseShape::Ogive: return diameter_m * std::sqrt(crh - 0.25);
  }
  assert(false && "unknown nose shape");
  return 0.0;
}

double li_chen_shallow_x_over_d(double impact_I, double geometry_N, double k) {
  const double pi = std::numbers::pi;
  return std::sqrt((4.0 * k / pi) * impact_I * (1.0 + k * pi / (4.0 * geometry_N)) /
                   (1.0 + impact_I / geometry_N));
}

double li_chen_deep_x_over_d(double impact_I, double geometry_N, double k) {
  const double pi = std::numbers::pi;
  return (2.0 / pi) * geometry_N *
             std::log((1.0 + impact_I / geometry_N) / (1.0 + k * pi / (4.0 * geometry_N))) +
         k;
}

double li_chen_seed_eq13_x_over_d(double impact_I, double geometry_N, double k) {
  const double pi = std::numbers::pi;
  const double inner = (1.0 + k * pi / (4.0 * geometry_N)) / (1.0 + impact_I / geometry_N) * (4.0 * k / pi) * impact_I;
  return 1.628 * std::pow(inner, 1.395);
}

LiChenResult li_chen_penetration(const LiChenInput& in) {
  validate(in);
  const double d = in.diameter_m;
  const double d3 = d * d * d;
  LiChenResult out;
  out.S = li_chen_strength_factor_S(in.fc_pa);
  out.N_star = li_chen_nose_factor_N_star(in.nose, in.crh);
  const double nose_length = in.nose_length_m ? *in.nose_length_m
                                              : li_chen_nose_length_m(in.nose, d, in.crh);
  out.k = 0.707 + nose_length / d;
  out.impact_function_I = in.mass_kg * in.velocity_m_s * in.velocity_m_s / (out.S * d3 * in.fc_pa);
  out.geometry_function_N = in.mass_kg / (out.N_star * in.density_kg_m3 * d3);
  // SPEC 8: the shallow formula (penetration no deeper than the crater, x <= k d)
  // holds while its own result is x/d <= k; beyond, the deep (tunnel) formula.
  // The shallow x/d grows with I, so this is I <= pi k / 4, where both give k.
  const double shallow =
      li_chen_shallow_x_over_d(out.impact_function_I, out.geometry_function_N, out.k);
  if (shallow <= out.k) {
    out.x_over_d = shallow;
    out.branch = "shallow";
  } else {
    out.x_over_d = li_chen_deep_x_over_d(out.impact_function_I, out.geometry_function_N, out.k);
    out.branch = "deep";
  }
  out.x_m = out.x_over_d * d;
  out.seed_eq13_x_over_d = li_chen_seed_eq13_x_over_d(out.impact_function_I, out.geometry_function_N, out.k);
  out.seed_eq13_x_m = out.seed_eq13_x_over_d * d;
  return out;
}

double fullard_ballistic_limit_m_s(const FullardInput& in) {
  require_positive(in.mass_kg, "mass_kg", "missile mass", "kg", bounds::kMaxMass_kg);
  validate_target(in);
  const double scaled = in.diameter_m * in.thickness_m * in.thickness_m / in.mass_kg;
  return fullard_coefficient(in) * std::pow(scaled, 2.0 / 3.0);
}

double fullard_mass_at_ballistic_limit_kg(const FullardInput& in, double velocity_m_s) {
  require_positive(velocity_m_s, "velocity_m_s", "ballistic limit velocity", "m/s", bounds::kMaxSpeed_m_s);
  validate_target(in);
  return in.diameter_m * in.thickness_m * in.thickness_m *
         std::pow(fullard_coefficient(in) / velocity_m_s, 1.5);
}

}  // namespace demcrete
