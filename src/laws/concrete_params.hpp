// The parameters of the concrete law (SPEC 3.1-3.5, 3.8 `[concrete]`), its own:
// the law functions (laws/concrete_law.hpp) read nothing else, and core/params.hpp
// holds one of these as Params::concrete. The defaults and their reasons are in
// docs/model.md.
#pragma once
#include <cstdint>

namespace demcrete {

// The concrete laws by name (`concrete.law`): the schema's choices, --keys and the
// summary's concrete_law come from this table. A law is a branch of the concrete
// law's functions (laws/concrete_law.*), its lane in core/link_kernel.cpp, its
// line here, its test and its section in docs/model-laws.md.
enum class ConcreteLaw : std::uint8_t { Hardening, Brittle };
struct ConcreteLawName {
  const char* name;
  ConcreteLaw law;
};
inline constexpr ConcreteLawName kConcreteLaws[] = {
    {"hardening", ConcreteLaw::Hardening},  // elastic / bilinear hardening / damage (SPEC 3.1-3.3)
    {"brittle", ConcreteLaw::Brittle},      // elastic-brittle (SPEC 3.5)
};
inline const char* concrete_law_name(ConcreteLaw law) {
  for (const ConcreteLawName& entry : kConcreteLaws)
    if (entry.law == law) return entry.name;
  return "?";
}
// Where a compacted link's tension is measured from (SPEC 3.1: the plastic origin).
enum class TensionOrigin : std::uint8_t { Plastic, Initial };

struct ConcreteParams {            // [concrete]
  ConcreteLaw law = ConcreteLaw::Hardening;
  double density_kg_m3 = 2400.0;   // bulk density (SPEC 1): a packed DE has this / the solid fraction
  double young_pa = 30e9;          // local E: K_n = E * R_avg
  double ks_over_kn = 0.2;         // calibrated: Poisson's ratio (docs/calibration.md)
  double cohesion_pa = 6.5e6;      // C, calibrated: f_c (Table 1's 4 MPa is the paper's own specimen's; docs/calibration.md)
  double friction_deg = 30.0;      // phi
  double softening = 5.0;          // zeta
  double tension_ratio = 0.1;      // gamma_t
  double zeta1 = 10.0;
  double zeta2 = 0.4;
  double sigma_c1_pa = 20e6;       // calibrated: f_t through the tensile limit gamma_t sigma_c1, and the start of compaction
  double eps_c2 = 0.02;            // calibrated: 650 MPa at eps_v 8-10 %
  double unload_ratio = 2.0;       // kappa_u: not calibrated (no unloading data), docs/calibration.md
  double rolling_stiffness = 2.0;  // beta_r, calibrated with eta: f_c
  double moment_limit = 1.0;       // eta, calibrated with beta_r: f_c
  double interaction_range = 1.45; // lambda, calibrated: Young's modulus (11.7 links per DE in the specimen)
  bool shear_breaks_link = true;
  // Contacts between concrete DEs (broken links, pairs never linked) compact on
  // the envelope of SPEC 3.1 instead of staying elastic (docs/model-laws.md).
  bool contact_hardening = true;
  TensionOrigin tension_origin = TensionOrigin::Plastic;
  // Contacts between concrete DEs transfer a moment too (SPEC 3.3's spring and
  // limit with the contact's force); SPEC 3.4: none.
  bool contact_moment = false;
};

}  // namespace demcrete
