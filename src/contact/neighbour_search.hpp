// Neighbour search: a uniform cell grid (cell edge >= the largest interaction
// range) feeding a Verlet list with a skin. O(N) per build. Pairs come out
// sorted by (first, second) whatever the thread count.
#pragma once
#include <cstddef>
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
// The same pairs with first in [first_begin, first_end) alone: the piece of the
// whole list between those firsts, bit for bit (each MPI rank searches its share).
void find_pairs(const std::vector<Vec3>& position, const std::vector<double>& radius, double range_factor,
                double margin, std::vector<CandidatePair>& pairs, std::size_t first_begin, std::size_t first_end);

// Brute-force O(N^2) reference for tests.
void find_pairs_brute_force(const std::vector<Vec3>& position, const std::vector<double>& radius,
                            double range_factor, double margin, std::vector<CandidatePair>& pairs);

}  // namespace demcrete
