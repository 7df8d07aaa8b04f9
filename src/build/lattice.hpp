// Regular packings: an FCC block of touching equal spheres (SPEC 4 builders;
// the same lattice as ../shared/bench/make_block.py).
#pragma once
#include <array>
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

// Centres of an FCC lattice of spheres of the given radius (nearest neighbours
// touching: cell edge 2 sqrt(2) R) whose spheres lie inside [0, size]^3.
std::vector<Vec3> fcc_block(const std::array<double, 3>& size_m, double radius_m);

// Whether fcc_block(size_m, radius_m) holds at least one sphere, without placing any.
bool fcc_block_holds_one(const std::array<double, 3>& size_m, double radius_m);

}  // namespace demcrete
