// The reinforced slab of SPEC 4, 5: a dense concrete packing in the slab box,
// the rebar grids near both faces, and the concrete making room for the bars.
#pragma once
#include <string>
#include <vector>

#include "build/packing.hpp"
#include "contact/neighbour_search.hpp"
#include "core/params.hpp"
#include "core/particles.hpp"

namespace demcrete {

using RebarLayout = RebarParams;

// Rebar DE centres, two orthogonal layers near each face (bars along x at
// cover + r, along y on top of them at cover + 3 r; mirrored at the top face),
// bars centred on the slab and spread evenly across it. Slab: [0, Lx] x [0, Ly] x [0, H].
// `pairs` receives the consecutive DEs of each bar (indices into the result).
std::vector<Vec3> rebar_centres(const SlabParams& slab, const RebarLayout& layout, std::vector<CandidatePair>& pairs);

// Heights (m) of the four rebar layers' axes, bottom to top.
std::vector<double> rebar_layer_heights(const SlabParams& slab, const RebarLayout& layout);

// Reinforcement ratio in % each way each face: the steel area of one layer
// crossing a section normal to its bars, over that section (width x thickness).
double reinforcement_pct_each_way_each_face(const SlabParams& slab, const RebarLayout& layout);

// The assembled slab: concrete and rebar DEs together, in Morton order.
struct SlabModel {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<Material> material;
  std::vector<std::uint8_t> fixed;        // within slab.fixed_border_m of a lateral face
  std::vector<CandidatePair> rebar_pairs;  // consecutive DEs of each bar (first < second)
  Packing packing;                         // the concrete packing around the bars
  std::size_t n_concrete = 0;
  std::size_t n_rebar = 0;
  std::size_t removed_for_rebar = 0;       // packed DEs still overlapping a bar beyond the tolerance, taken out
  double rebar_volume = 0.0;               // m^3, the bars as cylinders: n_rebar x pi r^2 x 2r
  double concrete_volume = 0.0;            // m^3, the slab's volume less the bars'
  double concrete_solid_fraction = 0.0;    // volume of the concrete DEs / concrete_volume
  double max_overlap_ratio = 0.0;          // largest concrete-steel overlap / smaller radius
};

// Overlap tolerance between a concrete DE and a bar DE, as a fraction of the
// smaller radius (the packing's own tolerance: docs/model.md).
constexpr double kSlabOverlapTolerance = 1e-3;

// Builds the slab: the bars, the concrete packed around them (the packing
// builder with the bars as fixed obstacles, cached), any concrete DE left
// overlapping a bar beyond the tolerance taken out, the lateral borders fixed.
SlabModel build_slab(const SlabParams& slab, const RebarParams& rebar, const PackingParams& packing,
                     std::uint64_t seed, const std::string& cache_dir);

}  // namespace demcrete
