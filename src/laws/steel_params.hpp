// The parameters of the rebar law (SPEC 3.6, 3.8 `[steel]`), its own: the law
// functions (laws/steel_law.hpp) read nothing else, and core/params.hpp holds one
// of these as Params::steel.
#pragma once

namespace demcrete {

struct SteelParams {               // [steel]
  double young_pa = 200e9;
  double yield_pa = 500e6;
  double rupture_strain = 0.10;
  double density_kg_m3 = 7850.0;
  double hardening_ratio = 0.0;    // post-yield stiffness / K_n (0: perfectly plastic)
};

}  // namespace demcrete
