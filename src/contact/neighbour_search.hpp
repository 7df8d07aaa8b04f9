// Neighbour search: a uniform cell grid (cell edge >= the largest interaction
// range) feeding a Verlet list with a skin. O(N) per build. Pairs come out
// sorted by (first, second) whatever the thread count.
#pragma once
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

struct ParticleStore;

struct CandidatePair {
  Index first, second;  // first < second
};

// All pairs with |x_i - x_j| <= range_factor * (R_i + R_j) + margin.
// Correct for any radius ratio: the cell edge follows the largest radius.
void find_pairs(const std::vector<Vec3>& position, const std::vector<double>& radius, double range_factor,
                double margin, std::vector<CandidatePair>& pairs);

// Brute-force O(N^2) reference for tests.
void find_pairs_brute_force(const std::vector<Vec3>& position, const std::vector<double>& radius,
                            double range_factor, double margin, std::vector<CandidatePair>& pairs);

}  // namespace demcrete
