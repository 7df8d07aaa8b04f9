#include "build/slab.hpp"

#include <cmath>
#include <stdexcept>

namespace demcrete {

std::vector<Vec3> rebar_centres(const SlabParams& slab, const RebarLayout& layout, std::vector<CandidatePair>& pairs) {
  const double lx = slab.size_m[0], ly = slab.size_m[1], h = slab.size_m[2];
  const double r = layout.bar_radius_m;
  const double bar_length = 2.0 * r * layout.des_per_bar;
  if (bar_length > std::min(lx, ly)) throw std::invalid_argument("rebar: bars longer than the slab");
  std::vector<Vec3> centres;
  // Layer heights: along-x bars at cover + r, along-y bars at cover + 3r (resting on
  // them), and the mirror images under the top face.
  const double z_x = layout.cover_m + r, z_y = layout.cover_m + 3.0 * r;
  const struct {
    int axis;  // 0: bars along x, 1: along y
    double z;
  } layers[4] = {{0, z_x}, {1, z_y}, {0, h - z_x}, {1, h - z_y}};
  for (const auto& layer : layers) {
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

}  // namespace demcrete
