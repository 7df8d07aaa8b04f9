// The paper's counts (docs/model.md, "The paper's counts"): which interactions
// carry force, which of those have reached the hardening stage, which are in
// tension; and the statistics over the initial links. A store set by hand.
#include <gtest/gtest.h>

#include "analysis/link_statistics.hpp"
#include "test_helpers.hpp"

namespace demcrete {
namespace {

TEST(LinkStatistics, ThePapersCountsOverTheInteractionsCarryingForce) {
  Simulation sim = test::empty_simulation();
  // Eight concrete DEs (two of them fixed) and two steel DEs.
  for (int k = 0; k < 8; ++k) sim.particles.add(Vec3(0.02 * k, 0, 0), 0.01, 2400, Material::Concrete, k >= 6);
  sim.particles.add(Vec3(0, 0.1, 0), 0.005, 7850, Material::Steel, false);
  sim.particles.add(Vec3(0.01, 0.1, 0), 0.005, 7850, Material::Steel, false);
  InteractionStore& s = sim.interactions;
  auto link = [&](Index a, Index b, LinkState state, std::uint8_t flags, double force) {
    LinkHistory h;
    h.state = state;
    h.flags = static_cast<std::uint8_t>(kWasCohesive | flags);
    s.push(a, b, InteractionKind::ConcreteLink, h);
    s.normal_force.back() = force;
  };
  auto contact = [&](Index a, Index b, std::uint8_t flags, double max_closure, double force) {
    LinkHistory h;
    h.flags = flags;
    h.max_closure = max_closure;
    s.push(a, b, InteractionKind::Contact, h);
    s.normal_force.back() = force;
  };
  link(0, 1, LinkState::Hardening1, kEverHardened, -2e4);  // carrying, hardened
  link(1, 2, LinkState::Unloading, kEverHardened, 5e2);    // carrying, hardened (has reached it), in tension
  link(2, 3, LinkState::Elastic, 0, 1e3);                  // carrying, in tension
  link(3, 4, LinkState::Elastic, 0, -1e3);                 // carrying
  contact(4, 5, kWasCohesive | kEverHardened | kBrokeInShear, 0.0, -3e3);  // broken link touching: carrying
  contact(0, 2, kWasCohesive | kEverHardened, 0.0, 0.0);    // broken link apart: not carrying
  contact(1, 3, 0, 1e-4, -5e3);                             // never linked, compacted: carrying, hardened
  link(6, 7, LinkState::Elastic, 0, 0.0);                   // between two fixed DEs: left out
  s.push(8, 9, InteractionKind::SteelLink, LinkHistory{});  // rebar link: not concrete
  s.history.back().flags = kWasSteel;
  s.normal_force.back() = 1e4;
  const LinkStatistics st = link_statistics(sim);
  // Carrying force: the four intact links off the fixed pair, two touching contacts.
  EXPECT_EQ(st.carrying, 6u);
  EXPECT_EQ(st.carrying_hardened, 3u);
  EXPECT_EQ(st.carrying_in_tension, 2u);
  EXPECT_DOUBLE_EQ(st.hardening_fraction(), 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(st.tension_fraction(), 2.0 / 6.0);
  // Over the seven concrete links created at t = 0 (two of them broken).
  EXPECT_EQ(st.initial_cohesive, 7u);
  EXPECT_EQ(st.broken, 2u);
  EXPECT_EQ(st.broken_in_shear, 1u);
  EXPECT_EQ(st.ever_hardened, 4u);
  EXPECT_EQ(st.in_tension, 2u);
  EXPECT_EQ(st.hardening_now(), 1u);
  EXPECT_EQ(st.by_state[static_cast<int>(LinkState::Broken)], 2u);
  // Damage: DE 2 lost one of its three links, DE 5 its only one.
  const std::vector<double> damage = damage_per_de(sim);
  EXPECT_DOUBLE_EQ(damage[2], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(damage[5], 1.0);
  EXPECT_DOUBLE_EQ(damage[3], 0.0);
}

}  // namespace
}  // namespace demcrete
