#include "build/slab.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "build/spatial_order.hpp"

namespace demcrete {

namespace {

struct Layer {
  int axis;  // 0: bars along x, 1: along y
  double z;
};

std::vector<Layer> layers_of(const SlabParams& slab, const RebarLayout& layout) {
  const double h = slab.size_m[2], r = layout.bar_radius_m;
  // Along-x bars at cover + r, along-y bars at cover + 3r (resting on them), and
  // the mirror images under the top face.
  const double z_x = layout.cover_m + r, z_y = layout.cover_m + 3.0 * r;
  return {{0, z_x}, {1, z_y}, {1, h - z_y}, {0, h - z_x}};
}

}  // namespace

std::vector<Vec3> rebar_centres(const SlabParams& slab, const RebarLayout& layout, std::vector<CandidatePair>& pairs) {
  const double lx = slab.size_m[0], ly = slab.size_m[1];
  const double r = layout.bar_radius_m;
  const double bar_length = 2.0 * r * layout.des_per_bar;
  if (bar_length > std::min(lx, ly)) throw std::invalid_argument("rebar: bars longer than the slab");
  if (layout.cover_m + 4.0 * r > 0.5 * slab.size_m[2])
    throw std::invalid_argument("rebar: the two grids of the faces overlap (cover + 2 bar diameters > half the thickness)");
  std::vector<Vec3> centres;
  for (const Layer& layer : layers_of(slab, layout)) {
    const double across = layer.axis == 0 ? ly : lx, along = layer.axis == 0 ? lx : ly;
    const double spacing = across / layout.bars_per_layer;
    for (int b = 0; b < layout.bars_per_layer; ++b) {
      const double offset = (b + 0.5) * spacing;
      const double start = 0.5 * (along - bar_length) + r;
      for (int k = 0; k < layout.des_per_bar; ++k) {
        const double s = start + 2.0 * r * k;
        if (k > 0) pairs.push_back({static_cast<Index>(centres.size() - 1), static_cast<Index>(centres.size())});
        centres.push_back(layer.axis == 0 ? Vec3(s, offset, layer.z) : Vec3(offset, s, layer.z));
      }
    }
  }
  return centres;
}

std::vector<double> rebar_layer_heights(const SlabParams& slab, const RebarLayout& layout) {
  std::vector<double> z;
  for (const Layer& layer : layers_of(slab, layout)) z.push_back(layer.z);
  return z;
}

double reinforcement_pct_each_way_each_face(const SlabParams& slab, const RebarLayout& layout) {
  // Bars along x cross a section of width Ly; 100 * n A_bar / (Ly H).
  const double area = kPi * layout.bar_radius_m * layout.bar_radius_m;
  return 100.0 * layout.bars_per_layer * area / (slab.size_m[1] * slab.size_m[2]);
}

SlabModel build_slab(const SlabParams& slab, const RebarParams& rebar, const PackingParams& pp, std::uint64_t seed,
                     const std::string& cache_dir) {
  SlabModel m;
  std::vector<Vec3> bars;
  if (rebar.enabled) bars = rebar_centres(slab, rebar, m.rebar_pairs);
  const double rs = rebar.bar_radius_m;
  // The concrete is packed around the bars: they are fixed obstacles of the packing.
  PackingSpec spec;
  spec.shape = PackingShape::Box;
  spec.size_m = Vec3(slab.size_m[0], slab.size_m[1], slab.size_m[2]);
  spec.r_min_m = pp.r_min_m;
  spec.r_max_m = pp.r_max_m;
  spec.seed = seed;
  spec.target_fraction = pp.solid_fraction;
  spec.obstacle_centres = bars;
  spec.obstacle_radii.assign(bars.size(), rs);
  m.packing = cached_packing(spec, cache_dir);

  // Any concrete DE still overlapping a bar beyond the tolerance is taken out.
  const std::size_t np = m.packing.centres.size(), nb = bars.size();
  std::vector<Vec3> x(m.packing.centres);
  std::vector<double> r(m.packing.radii);
  x.insert(x.end(), bars.begin(), bars.end());
  r.insert(r.end(), nb, rs);
  std::vector<CandidatePair> pairs;
  find_pairs(x, r, 1.0, 0.0, pairs);
  std::vector<char> keep(np, 1);
  for (const CandidatePair& c : pairs) {
    if (c.first >= np || c.second < np) continue;  // concrete-steel pairs only
    const double overlap = r[c.first] + r[c.second] - (x[c.second] - x[c.first]).norm();
    const double ratio = overlap / std::min(r[c.first], r[c.second]);
    if (ratio > kSlabOverlapTolerance) keep[c.first] = 0;
  }
  // The kept concrete DEs, then the bars' (the Morton order below mixes them).
  std::vector<Vec3> centres;
  std::vector<double> radii;
  for (std::size_t k = 0; k < np; ++k) {
    if (!keep[k]) {
      ++m.removed_for_rebar;
      continue;
    }
    centres.push_back(m.packing.centres[k]);
    radii.push_back(m.packing.radii[k]);
  }
  const std::size_t nc = centres.size();
  double concrete_volume = 0.0;
  for (std::size_t k = 0; k < nc; ++k) concrete_volume += 4.0 / 3.0 * kPi * std::pow(radii[k], 3);
  centres.insert(centres.end(), bars.begin(), bars.end());
  radii.insert(radii.end(), nb, rs);
  for (const CandidatePair& c : pairs) {
    if (c.first >= np || c.second < np || !keep[c.first]) continue;
    const double overlap = r[c.first] + r[c.second] - (x[c.second] - x[c.first]).norm();
    m.max_overlap_ratio = std::max(m.max_overlap_ratio, overlap / std::min(r[c.first], r[c.second]));
  }

  // Concrete and rebar DEs together in Morton order of cells R_min wide: DEs
  // close in space get close indices (the packing lists them by radius), and a
  // bar's DEs share force blocks with the concrete around them, so the gather
  // has few links to add (docs/performance.md). The bar pairs follow.
  m.n_concrete = nc;
  m.n_rebar = nb;
  const std::vector<std::size_t> order = morton_order(centres, pp.r_min_m);
  m.centres = permuted(centres, order);
  m.radii = permuted(radii, order);
  std::vector<Index> position(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    position[order[k]] = static_cast<Index>(k);
    m.material.push_back(order[k] < nc ? Material::Concrete : Material::Steel);
  }
  for (CandidatePair& c : m.rebar_pairs) {
    const Index a = position[nc + c.first], b = position[nc + c.second];
    c.first = std::min(a, b);
    c.second = std::max(a, b);
  }
  // The room the bars leave is the slab less the bars themselves (cylinders of
  // the bar's diameter, one DE diameter long per DE), so that the concrete DEs,
  // of density rho_c / solid fraction, weigh what the slab's concrete does (SPEC 1).
  m.rebar_volume = nb * kPi * rs * rs * (2.0 * rs);
  m.concrete_volume = spec.size_m.prod() - m.rebar_volume;
  m.concrete_solid_fraction = concrete_volume / m.concrete_volume;

  const double b = slab.fixed_border_m;
  const Vec3 hi = spec.size_m;
  m.fixed.resize(m.centres.size());
  for (std::size_t k = 0; k < m.centres.size(); ++k) {
    const Vec3& c = m.centres[k];
    m.fixed[k] = c.x() < b || c.x() > hi.x() - b || c.y() < b || c.y() > hi.y() - b;
  }
  return m;
}

}  // namespace demcrete
