// The reinforced slab builder (SPEC 4, 5): the reference rebar layout, and
// concrete packed around the bars.
#include <gtest/gtest.h>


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
  // 32 bars of 10 mm in a 1.46 m x 0.208 m section: 0.83 % each way each face (SPEC 5: about 0.8 %).
  const double ratio = 100.0 * 32 * kPi * 0.005 * 0.005 / (1.46 * 0.208);
  EXPECT_NEAR(ratio, 0.83, 0.01);
}

}  // namespace
}  // namespace demcrete
