#include "analysis/formula_json.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace demcrete {

namespace {

// Inputs within their bounds can still give an overflow (a huge mass on a tiny
// diameter): refused, never reported as null.
nlohmann::ordered_json finite_only(nlohmann::ordered_json report) {
  const std::string formula = report["formula"];
  for (const auto& [key, value] : report.items())
    if (value.is_number() && !std::isfinite(value.get<double>()))
      throw InputError("formula", -1,
                       formula + " gives a non-finite " + key +
                           " for these inputs; expected inputs of a real missile and target");
  return report;
}

}  // namespace

const char* nose_shape_name(NoseShape nose) {
  switch (nose) {
    case NoseShape::Flat: return "flat";
    case NoseShape::Hemispherical: return "hemispherical";
    case NoseShape::Ogive: return "ogive";
  }
  return "flat";
}

NoseShape parse_nose_shape(const std::string& text) {
  if (text == "flat") return NoseShape::Flat;
  if (text == "hemispherical") return NoseShape::Hemispherical;
  if (text == "ogive") return NoseShape::Ogive;
  throw InputError("--nose", 0, "unknown nose shape " + quote_input(text) + "; expected flat, hemispherical or ogive");
}

nlohmann::ordered_json li_chen_report(const LiChenInput& in) {
  const LiChenResult r = li_chen_penetration(in);
  nlohmann::ordered_json out;
  out["formula"] = "li-chen";
  out["mass_kg"] = in.mass_kg;
  out["velocity_m_s"] = in.velocity_m_s;
  out["diameter_m"] = in.diameter_m;
  out["fc_pa"] = in.fc_pa;
  out["density_kg_m3"] = in.density_kg_m3;
  out["nose"] = nose_shape_name(in.nose);
  out["nose_length_m"] =
      in.nose_length_m ? *in.nose_length_m : li_chen_nose_length_m(in.nose, in.diameter_m, in.crh);
  if (in.nose == NoseShape::Ogive) out["crh"] = in.crh;
  out["x_m"] = r.x_m;
  out["x_over_d"] = r.x_over_d;
  out["branch"] = r.branch;
  out["impact_function_I"] = r.impact_function_I;
  out["geometry_function_N"] = r.geometry_function_N;
  out["k"] = r.k;
  out["S"] = r.S;
  out["N_star"] = r.N_star;
  out["seed_eq13_x_m"] = r.seed_eq13_x_m;  // the paper's appendix Eq. 13 as printed, for x/d < 5
  out["seed_eq13_x_over_d"] = r.seed_eq13_x_over_d;
  return finite_only(std::move(out));
}

nlohmann::ordered_json fullard_report(const FullardInput& in, std::optional<double> velocity) {
  const double ballistic_limit = fullard_ballistic_limit_m_s(in);
  nlohmann::ordered_json out;
  out["formula"] = "fullard";
  out["mass_kg"] = in.mass_kg;
  if (velocity) out["velocity_m_s"] = *velocity;
  out["diameter_m"] = in.diameter_m;
  out["thickness_m"] = in.thickness_m;
  out["reinforcement_pct"] = in.reinforcement_pct;
  out["fc_pa"] = in.fc_pa;
  out["density_kg_m3"] = in.density_kg_m3;
  out["nose"] = "flat";
  out["ballistic_limit_m_s"] = ballistic_limit;
  if (velocity) {
    // With a velocity: how it compares, and the mass whose limit it is.
    out["mass_at_ballistic_limit_kg"] = fullard_mass_at_ballistic_limit_kg(in, *velocity);
    out["velocity_over_ballistic_limit"] = *velocity / ballistic_limit;
  }
  return finite_only(std::move(out));
}

}  // namespace demcrete
