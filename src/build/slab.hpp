// The reinforced slab of SPEC 4/5: the rebar grids near both faces (the concrete
// packed around them comes with the impact issue).
#pragma once
#include <vector>

#include "contact/neighbour_search.hpp"
#include "core/params.hpp"

namespace demcrete {

struct RebarLayout {
  int bars_per_layer = 32;     // per grid layer
  int des_per_bar = 136;       // DEs of radius bar_radius, edge to edge
  double bar_radius_m = 0.005; // 10 mm bars
  double cover_m = 0.02;       // concrete cover to the outer layer's bar surface
};

// Rebar DE centres, two orthogonal layers near each face (bars along x at
// cover + r, along y on top of them at cover + 3 r; mirrored at the top face),
// bars centred on the slab and spread evenly across it. Slab: [0, Lx] x [0, Ly] x [0, H].
std::vector<Vec3> rebar_centres(const SlabParams& slab, const RebarLayout& layout, std::vector<CandidatePair>& pairs);

}  // namespace demcrete
