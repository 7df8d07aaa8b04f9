// The reinforced slab builder (SPEC 4, 5): the reference rebar layout.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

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

// The small slab of the impact test: 0.4 x 0.4 x 0.1 m, 6 bars of 36 DEs per layer.
struct SmallSlab {
  SlabParams slab;
  RebarParams rebar;
  PackingParams packing;
  SmallSlab() {
    slab.size_m = {0.4, 0.4, 0.1};
    slab.fixed_border_m = 0.05;
    rebar.bars_per_layer = 6;
    rebar.des_per_bar = 36;
    rebar.cover_m = 0.012;
    packing.r_min_m = 0.008;
    packing.r_max_m = 0.016;
  }
};

const SlabModel& small_slab() {
  static const SlabModel m = [] {
    const SmallSlab s;
    const std::string cache = ::testing::TempDir() + "demcrete-slab-cache";
    return build_slab(s.slab, s.rebar, s.packing, 1, cache);
  }();
  return m;
}

TEST(Slab, ConcretePackedAroundTheBarsWithoutOverlap) {
  const SlabModel& m = small_slab();
  ASSERT_EQ(m.n_rebar, 4u * 6u * 36u);
  ASSERT_EQ(m.centres.size(), m.n_concrete + m.n_rebar);
  EXPECT_GT(m.n_concrete, 700u);
  std::vector<std::size_t> concrete, steel;
  for (std::size_t k = 0; k < m.centres.size(); ++k)
    (m.material[k] == Material::Concrete ? concrete : steel).push_back(k);
  ASSERT_EQ(concrete.size(), m.n_concrete);
  ASSERT_EQ(steel.size(), m.n_rebar);
  // Every concrete-steel pair: centre distance >= R_c + R_s - 1e-3 min(R) (brute force).
  double worst = -1.0;
  for (std::size_t c : concrete)
    for (std::size_t b : steel) {
      const double overlap = m.radii[c] + m.radii[b] - (m.centres[c] - m.centres[b]).norm();
      worst = std::max(worst, overlap / std::min(m.radii[c], m.radii[b]));
    }
  EXPECT_LE(worst, kSlabOverlapTolerance);
  EXPECT_NEAR(worst, m.max_overlap_ratio, 1e-12);
  // Concrete inside the slab box (up to the packing tolerance), radii in range.
  for (std::size_t k : concrete) {
    EXPECT_GE(m.radii[k], 0.008);
    EXPECT_LE(m.radii[k], 0.016);
    EXPECT_GE(m.centres[k].z() - m.radii[k], -1e-3 * m.radii[k]);
    EXPECT_LE(m.centres[k].z() + m.radii[k], 0.1 + 1e-3 * m.radii[k]);
  }
  for (std::size_t k : steel) EXPECT_EQ(m.radii[k], 0.005);
  // Concrete and steel in one Morton order: consecutive DEs are neighbours in
  // space, a few radii apart on average (in the packing's radius order they would
  // be about a third of the slab apart, 0.15 m), and the bars' DEs are spread
  // through the store, not gathered at its end.
  double step = 0.0;
  for (std::size_t k = 1; k < m.centres.size(); ++k) step += (m.centres[k] - m.centres[k - 1]).norm();
  EXPECT_LT(step / static_cast<double>(m.centres.size() - 1), 3.0 * 0.016);
  EXPECT_LT(steel.front(), m.centres.size() / 4);
  EXPECT_GT(steel.back(), 3 * m.centres.size() / 4);
  // The packing fills the room the bars leave, the slab less the bars as
  // cylinders one DE diameter long per DE: solid fraction of that volume.
  double volume = 0.0;
  for (std::size_t k : concrete) volume += 4.0 / 3.0 * kPi * std::pow(m.radii[k], 3);
  const double bars = m.n_rebar * kPi * 0.005 * 0.005 * 0.010;
  const double room = 0.4 * 0.4 * 0.1 - bars;
  EXPECT_NEAR(m.rebar_volume, bars, 1e-15);
  EXPECT_NEAR(m.concrete_volume, room, 1e-15);
  EXPECT_NEAR(m.concrete_solid_fraction, volume / room, 1e-12);
  EXPECT_GT(m.concrete_solid_fraction, 0.45);
}

TEST(Slab, BarPairsAndFixedBorders) {
  const SlabModel& m = small_slab();
  // 24 bars of 36 DEs: 35 pairs each, 1 cm apart (touching 5 mm DEs), both steel.
  EXPECT_EQ(m.rebar_pairs.size(), 4u * 6u * 35u);
  std::vector<int> pairs_of(m.centres.size(), 0);
  for (const CandidatePair& c : m.rebar_pairs) {
    ASSERT_LT(c.first, c.second);
    EXPECT_EQ(m.material[c.first], Material::Steel);
    EXPECT_EQ(m.material[c.second], Material::Steel);
    EXPECT_NEAR((m.centres[c.second] - m.centres[c.first]).norm(), 0.01, 1e-12);
    ++pairs_of[c.first];
    ++pairs_of[c.second];
  }
  // Each bar a chain: its two ends in one pair, its other DEs in two.
  std::size_t ends = 0;
  for (std::size_t k = 0; k < m.centres.size(); ++k) {
    if (m.material[k] != Material::Steel) continue;
    EXPECT_TRUE(pairs_of[k] == 1 || pairs_of[k] == 2) << k;
    if (pairs_of[k] == 1) {
      ++ends;
      // Bars end 2 cm inside the lateral faces (0.36 m bars in 0.4 m): in the fixed border.
      EXPECT_TRUE(m.fixed[k]) << k;
    }
  }
  EXPECT_EQ(ends, 2u * 4u * 6u);
  std::size_t fixed = 0;
  for (std::size_t k = 0; k < m.centres.size(); ++k) {
    const Vec3& x = m.centres[k];
    const bool border = x.x() < 0.05 || x.x() > 0.35 || x.y() < 0.05 || x.y() > 0.35;
    EXPECT_EQ(m.fixed[k] != 0, border) << k;
    fixed += m.fixed[k];
  }
  EXPECT_GT(fixed, 0u);
}

TEST(Slab, ReinforcementRatioAndLayerDepths) {
  SlabParams slab;
  const RebarParams rebar;
  // 32 bars of 10 mm across 1.46 m x 0.208 m: 100 * 32 * pi * 0.005^2 / (1.46 * 0.208).
  EXPECT_NEAR(reinforcement_pct_each_way_each_face(slab, rebar), 100.0 * 32 * kPi * 25e-6 / (1.46 * 0.208), 1e-12);
  const std::vector<double> z = rebar_layer_heights(slab, rebar);
  ASSERT_EQ(z.size(), 4u);
  EXPECT_NEAR(z[0], 0.025, 1e-12);
  EXPECT_NEAR(z[1], 0.035, 1e-12);
  EXPECT_NEAR(z[2], 0.208 - 0.035, 1e-12);
  EXPECT_NEAR(z[3], 0.208 - 0.025, 1e-12);
}

}  // namespace
}  // namespace demcrete
