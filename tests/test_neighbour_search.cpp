// The cell-grid search finds exactly the pairs a brute-force search finds,
// whole or in pieces of firsts.
#include <gtest/gtest.h>

#include <iterator>
#include <random>

#include "contact/neighbour_search.hpp"

namespace demcrete {
namespace {

struct Case {
  int n;
  double range_factor;
  double margin;
  unsigned seed;
};

class NeighbourSearch : public ::testing::TestWithParam<Case> {};

TEST_P(NeighbourSearch, MatchesBruteForceOnPolydisperseSets) {
  const Case c = GetParam();
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Vec3> x;
  std::vector<double> r;
  // Radius ratio 4 (5-20 mm as in the slab), a dense-ish cloud so many pairs exist,
  // plus a few far outliers that stretch the grid.
  const double box = 0.02 * std::cbrt(static_cast<double>(c.n));
  for (int p = 0; p < c.n; ++p) {
    r.push_back(0.005 + 0.015 * u01(rng));
    x.push_back(Vec3(u01(rng), u01(rng), u01(rng)) * box);
  }
  x.push_back(Vec3(100, -50, 3));
  r.push_back(0.02);
  x.push_back(Vec3(100.01, -50, 3));
  r.push_back(0.005);
  std::vector<CandidatePair> grid, brute;
  find_pairs(x, r, c.range_factor, c.margin, grid);
  find_pairs_brute_force(x, r, c.range_factor, c.margin, brute);
  ASSERT_GT(brute.size(), static_cast<std::size_t>(c.n));
  ASSERT_EQ(grid.size(), brute.size());
  for (std::size_t k = 0; k < brute.size(); ++k) {
    EXPECT_EQ(grid[k].first, brute[k].first) << k;
    EXPECT_EQ(grid[k].second, brute[k].second) << k;
  }
  // Searched in pieces of firsts (as MPI ranks search their shares; one piece
  // empty, one of the last DE alone) and joined in order: the same list.
  const std::size_t n = x.size(), cuts[] = {0, n / 3, n / 3, n - 1, n};
  std::vector<CandidatePair> joined, piece;
  for (std::size_t k = 0; k + 1 < std::size(cuts); ++k) {
    find_pairs(x, r, c.range_factor, c.margin, piece, cuts[k], cuts[k + 1]);
    for (const CandidatePair& q : piece) EXPECT_TRUE(q.first >= cuts[k] && q.first < cuts[k + 1]);
    joined.insert(joined.end(), piece.begin(), piece.end());
  }
  ASSERT_EQ(joined.size(), brute.size());
  for (std::size_t k = 0; k < brute.size(); ++k) {
    EXPECT_EQ(joined[k].first, brute[k].first) << k;
    EXPECT_EQ(joined[k].second, brute[k].second) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(RadiusRatioFour, NeighbourSearch,
                         ::testing::Values(Case{500, 1.0, 0.0, 1}, Case{2000, 1.0, 0.001, 2}, Case{1500, 1.5, 0.0, 3},
                                           Case{1000, 2.0, 0.002, 4}));

}  // namespace
}  // namespace demcrete
