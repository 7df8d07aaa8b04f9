// The reinforced slab builder (SPEC 4, 5): the reference rebar layout.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "build/slab.hpp"

namespace demcrete {
namespace {

TEST(Slab, ReferenceRebarLayout) {
  SlabParams slab;  // 1.46 x 1.46 x 0.208 m
  std::vector<CandidatePair> pairs;
  const std::vector<Vec3> bars = rebar_centres(slab, RebarLayout{}, pairs);
  EXPECT_EQ(bars.size(), 17408u);           // 4 grids x 32 bars x 136 DEs (SPEC 5)
  EXPECT_EQ(pairs.size(), 4u * 32u * 135u);  // consecutive DEs of each bar
  for (const CandidatePair& c : pairs) EXPECT_NEAR((bars[c.second] - bars[c.first]).norm(), 0.01, 1e-12);  // edge to edge
  for (const Vec3& x : bars) {
    EXPECT_GE(x.z() - 0.005, 0.02 - 1e-12);    // cover 20 mm at the bottom
    EXPECT_LE(x.z() + 0.005, 0.188 + 1e-12);   // and at the top
    EXPECT_GE(std::min(x.x(), x.y()), 0.005);  // inside the slab
  }
  // The bottom layer along x: its bars, counted from the layout, cross a 1.46 m x 0.208 m
  // section; 32 bars of 10 mm give 0.83 % each way each face (SPEC 5: about 0.8 %).
  std::set<double> bars_along_x;
  for (std::size_t k = 1; k < bars.size(); ++k)
    if (std::fabs(bars[k].z() - 0.025) < 1e-12 && bars[k].y() == bars[k - 1].y()) bars_along_x.insert(bars[k].y());
  const double ratio = 100.0 * bars_along_x.size() * kPi * 0.005 * 0.005 / (1.46 * 0.208);
  EXPECT_EQ(bars_along_x.size(), 32u);
  EXPECT_NEAR(ratio, 0.83, 0.01);
}

}  // namespace
}  // namespace demcrete
