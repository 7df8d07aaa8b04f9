// The Morton order the slab builder gives its concrete DEs (memory
// locality of the force loop).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>

#include "build/slab.hpp"
#include "build/spatial_order.hpp"

namespace demcrete {
namespace {

// Interleaves the bits one at a time: bit b of x, y, z goes to bit 3b, 3b+1, 3b+2.
std::uint64_t morton_by_hand(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  std::uint64_t key = 0;
  for (int b = 0; b < 21; ++b)
    key |= ((x >> b) & 1) << (3 * b) | ((y >> b) & 1) << (3 * b + 1) | ((z >> b) & 1) << (3 * b + 2);
  return key;
}

// The 8 cells of a 2 x 2 x 2 block come out x fastest, then y, then z.
TEST(SpatialOrder, EightCellsInZOrder) {
  const std::vector<Vec3> points = {{1.5, 1.5, 1.5}, {0.5, 0.5, 0.5}, {0.5, 1.5, 0.5}, {1.5, 0.5, 1.5},
                                    {1.5, 0.5, 0.5}, {0.5, 0.5, 1.5}, {1.5, 1.5, 0.5}, {0.5, 1.5, 1.5}};
  // Keys x + 2y + 4z: 7, 0, 2, 5, 1, 4, 3, 6.
  const std::vector<std::size_t> expected = {1, 4, 2, 6, 5, 3, 7, 0};
  // The lowest point sets the origin, at 0.5: the cells are [0.5, 1.5) and [1.5, 2.5).
  EXPECT_EQ(morton_order(points, 1.0), expected);
}

// Shuffled points of a 37 x 23 x 11 grid (cells 1 m apart, origin at the lowest):
// the order is a permutation, and the keys interleaved bit by bit never decrease.
TEST(SpatialOrder, KeysNeverDecreaseAndTiesKeepTheirOrder) {
  std::vector<Vec3> points;
  for (int z = 0; z < 11; ++z)
    for (int y = 0; y < 23; ++y)
      for (int x = 0; x < 37; ++x) points.emplace_back(x + 0.25, y + 0.25, z + 0.25);
  std::mt19937 rng(7);
  std::shuffle(points.begin(), points.end(), rng);
  points.push_back(points[10] + Vec3(0.1, 0.1, 0.1));  // same cell as point 10: comes right after it
  const std::vector<std::size_t> order = morton_order(points, 1.0);
  ASSERT_EQ(order.size(), points.size());
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  auto key = [&](std::size_t k) {
    const Vec3 c = points[k] - Vec3(0.25, 0.25, 0.25);
    return morton_by_hand(static_cast<std::uint64_t>(c.x()), static_cast<std::uint64_t>(c.y()), static_cast<std::uint64_t>(c.z()));
  };
  for (std::size_t k = 1; k < order.size(); ++k) ASSERT_LE(key(order[k - 1]), key(order[k]));
  const auto at = std::find(order.begin(), order.end(), std::size_t{10});
  ASSERT_NE(at + 1, order.end());
  EXPECT_EQ(*(at + 1), points.size() - 1);
  EXPECT_THROW(morton_order(points, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace demcrete
