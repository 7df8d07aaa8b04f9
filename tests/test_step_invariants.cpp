// Invariants of the time step's organisation (docs/performance.md):
// the same bits whatever the thread count, whatever the moment the Verlet list
// is rebuilt, and a per-DE index that matches the store.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "build/lattice.hpp"
#include "test_helpers.hpp"

namespace demcrete {
namespace {

// A bonded FCC block crushed from the top, with damping and gravity, through
// hardening, rupture and new contacts; a few free DEs dropped on it so that
// frictional contacts form and separate, and the list gets rebuilt.
Simulation crushed_block(bool contact_hardening = false) {
  Simulation sim = test::empty_simulation();
  sim.params.concrete.contact_hardening = contact_hardening;
  sim.params.simulation.cohesive = true;
  sim.params.simulation.damping = 0.05;
  sim.params.simulation.gravity = Vec3(0, 0, -9.81);
  sim.params.concrete.interaction_range = 1.4;
  const double r = 0.005;
  const std::vector<Vec3> centres = fcc_block({0.05, 0.05, 0.06}, r);
  double z_max = 0;
  for (const Vec3& x : centres) z_max = std::max(z_max, x.z());
  for (const Vec3& x : centres) {
    const bool bottom = x.z() < 1.5 * r, top = x.z() > z_max - 0.5 * r;
    sim.particles.add(x, r, 2400, Material::Concrete, bottom || top, top ? Vec3(0, 0, -8.0) : Vec3::Zero());
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int k = 0; k < 20; ++k)
    sim.particles.add(Vec3(0.05 * u01(rng), 0.05 * u01(rng), z_max + 0.02 + 0.01 * k), 0.004 + 0.002 * u01(rng), 2400,
                      Material::Concrete, false, Vec3(u01(rng) - 0.5, u01(rng) - 0.5, -3.0));
  sim.walls.push_back(test::plane(Vec3::Zero(), Vec3::UnitZ(), 20.0));
  return sim;
}

void expect_same_bits(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t p = 0; p < a.particles.size(); ++p) {
    for (int d = 0; d < 3; ++d) {
      ASSERT_EQ(a.particles.position[p][d], b.particles.position[p][d]) << "DE " << p;
      ASSERT_EQ(a.particles.velocity[p][d], b.particles.velocity[p][d]) << "DE " << p;
      ASSERT_EQ(a.particles.angular_velocity[p][d], b.particles.angular_velocity[p][d]) << "DE " << p;
    }
  }
  const EnergySnapshot ea = a.energy_snapshot(), eb = b.energy_snapshot();
  EXPECT_EQ(ea.kinetic, eb.kinetic);
  EXPECT_EQ(ea.elastic, eb.elastic);
  EXPECT_EQ(ea.ledger.plastic, eb.ledger.plastic);
  EXPECT_EQ(ea.ledger.rupture, eb.ledger.rupture);
  EXPECT_EQ(ea.ledger.friction, eb.ledger.friction);
  EXPECT_EQ(ea.ledger.damping, eb.ledger.damping);
}

TEST(StepInvariants, BondedBlockSameBitsWithOneAndTwoThreads) {
  const int threads = omp_get_max_threads();
  Simulation one = crushed_block(), two = crushed_block();
  omp_set_num_threads(1);
  one.initialise();
  for (int s = 0; s < 1500; ++s) one.step();
  omp_set_num_threads(2);
  two.initialise();
  for (int s = 0; s < 1500; ++s) two.step();
  omp_set_num_threads(threads);
  // The run did go through the cases the fast path does not take.
  std::size_t broken = 0, hardened = 0;
  for (const LinkHistory& h : one.interactions.history) {
    broken += is_broken_link(h);
    hardened += (h.flags & kEverHardened) != 0;
  }
  EXPECT_GT(broken, 0u);
  EXPECT_GT(hardened, 0u);
  EXPECT_GT(one.energy.friction, 0.0);
  expect_same_bits(one, two);
}

// With contacts that compact (concrete.contact_hardening), the same: their
// general path is summed in the same order, and a compacted contact keeps its
// history whatever the moment the list is rebuilt.
TEST(StepInvariants, HardeningContactsSameBitsWithOneAndTwoThreadsAndAnyRebuild) {
  const int threads = omp_get_max_threads();
  Simulation one = crushed_block(true), two = crushed_block(true), eager = crushed_block(true);
  omp_set_num_threads(1);
  one.initialise();
  eager.initialise();
  for (int s = 0; s < 1500; ++s) {
    one.step();
    eager.move_particle(0, eager.particles.position[0]);  // a move, if in place: the list is rebuilt
    eager.step();
  }
  omp_set_num_threads(2);
  two.initialise();
  for (int s = 0; s < 1500; ++s) two.step();
  omp_set_num_threads(threads);
  std::size_t compacted = 0;
  for (const LinkHistory& h : one.interactions.history)
    compacted += h.kind == InteractionKind::Contact && h.max_closure > 0.0;
  EXPECT_GT(compacted, 0u);
  expect_same_bits(one, two);
  expect_same_bits(one, eager);
}

// The forces do not depend on when the list is rebuilt: pairs join or leave it
// only while apart, without force or history (docs/performance.md).
TEST(StepInvariants, SameBitsWhenTheVerletListIsRebuiltEveryStep) {
  Simulation lazy = crushed_block(), eager = crushed_block();
  lazy.initialise();
  eager.initialise();
  for (int s = 0; s < 1500; ++s) {
    lazy.step();
    eager.move_particle(0, eager.particles.position[0]);  // a move, if in place: the list is rebuilt
    eager.step();
  }
  EXPECT_GT(lazy.rebuild_count, 1);
  EXPECT_LT(lazy.rebuild_count, eager.rebuild_count);
  expect_same_bits(lazy, eager);
}

// The crushed block's bottom layer is fixed at rest (frozen): the links inside it
// keep zero force, so after a step they are flagged and left out of the force
// loop (docs/performance.md). Once one of those DEs is set moving they are
// computed again, with the force of the law.
TEST(StepInvariants, FrozenPairsAreLeftOutUntilADeMoves) {
  Simulation sim = crushed_block();
  sim.initialise();
  for (int s = 0; s < 5; ++s) sim.step();
  const InteractionStore& st = sim.interactions;
  const ParticleStore& P = sim.particles;
  auto frozen = [&](Index p) {
    return P.fixed[p] == kFullyFixed && P.velocity[p] == Vec3::Zero() && P.angular_velocity[p] == Vec3::Zero();
  };
  std::size_t flagged = 0;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const bool at_rest = st.normal_force[k] == 0.0 && st.shear_force[k] == Vec3::Zero() && st.moment[k] == Vec3::Zero();
    const bool frozen_pair = frozen(st.first[k]) && frozen(st.second[k]);
    EXPECT_EQ((st.history[k].flags & kFrozenAtRest) != 0, frozen_pair && at_rest) << k;
    flagged += (st.history[k].flags & kFrozenAtRest) != 0;
  }
  ASSERT_GT(flagged, 10u);
  // Set one bottom DE moving away from a partner along their link at 0.1 m/s
  // (still fixed: a prescribed motion).
  std::size_t link = st.size();
  for (std::size_t k = 0; k < st.size() && link == st.size(); ++k)
    if ((st.history[k].flags & kFrozenAtRest) && st.history[k].kind == InteractionKind::ConcreteLink) link = k;
  ASSERT_LT(link, st.size());
  const Index moving = st.first[link], other = st.second[link];
  const Vec3 away = (P.position[moving] - P.position[other]).normalized();
  const double speed = 0.1;
  sim.particles.velocity[moving] = speed * away;
  sim.step();  // its force at the positions of t (opening 0), then the DE moves by v dt
  EXPECT_EQ(st.history[link].flags & kFrozenAtRest, 0);
  sim.step();  // its force at an opening of v dt
  EXPECT_EQ(st.history[link].flags & kFrozenAtRest, 0);
  // By hand: F = K_n u = E R_avg v dt (elastic branch, SPEC 3.1; tension > 0).
  const double r_avg = 0.5 * (P.radius[moving] + P.radius[other]);
  const double expected = sim.params.concrete.young_pa * r_avg * speed * sim.dt;
  EXPECT_GT(expected, 0.0);
  EXPECT_NEAR(st.normal_force[link], expected, 1e-6 * expected);
}

// A contact apart with no stored force, shear or moment is left out of the force
// loop (docs/performance.md); it must still come back with the law's force at the
// first step where the spheres overlap. Two frictional spheres, off-centre, close
// in: by hand, F = -K_n (2R - D) with K_n = E R_avg at each step's positions
// (SPEC 3.4) and exactly 0 while apart, when the velocities do not change. After
// the rebound the shear they held is released, and they fly apart unchanged.
// Both DEs move, so the gap closes twice as fast as the largest displacement
// grows: a contact left asleep until that displacement reached its whole gap,
// rather than half of it, would miss its first overlapping steps (checked).
TEST(StepInvariants, ContactsApartAreLeftOutAndTouchWithTheLawsForce) {
  Simulation sim = test::empty_simulation();
  sim.params.concrete.friction_deg = 30.0;
  sim.params.simulation.dt_safety = 0.02;
  const double r = 0.01, young = sim.params.concrete.young_pa;
  sim.particles.add(Vec3(-0.0103, 0, 0), r, 2400, Material::Concrete, false, Vec3(0.5, 0.05, 0));
  sim.particles.add(Vec3(0.0103, 0.002, 0), r, 2400, Material::Concrete, false, Vec3(-0.5, -0.05, 0));
  sim.initialise();
  ASSERT_EQ(sim.interactions.size(), 1u);  // within the skin from the start
  const InteractionStore& st = sim.interactions;
  const ParticleStore& P = sim.particles;
  int apart_before = 0, touching = 0, apart_after = 0;
  bool touched = false, sheared = false;
  for (int s = 0; s < 200000 && apart_after < 50; ++s) {
    const double distance = (P.position[1] - P.position[0]).norm();
    const Vec3 v0 = P.velocity[0], v1 = P.velocity[1];
    sim.step();  // forces at the positions before it
    ASSERT_EQ(st.size(), 1u);
    if (distance < 2 * r) {
      touched = true;
      ++touching;
      const double expected = -young * r * (2 * r - distance);
      ASSERT_NEAR(st.normal_force[0], expected, 1e-9 * std::fabs(expected)) << "step " << s;
      sheared = sheared || st.shear_force[0].norm() > 0.0;
    } else {
      ASSERT_EQ(st.normal_force[0], 0.0) << "step " << s;
      ASSERT_EQ(st.shear_force[0], Vec3::Zero()) << "step " << s;
      ASSERT_EQ(P.velocity[0], v0) << "step " << s;
      ASSERT_EQ(P.velocity[1], v1) << "step " << s;
      ++(touched ? apart_after : apart_before);
    }
  }
  EXPECT_GT(apart_before, 10);
  EXPECT_GT(touching, 20);
  EXPECT_EQ(apart_after, 50);
  EXPECT_TRUE(sheared);
  EXPECT_GT(sim.energy.friction, 0.0);  // the shear released at separation, and any sliding
}

// A DE moved from outside the step (Simulation::move_particle) far beyond the
// list's skin, onto another: the next step finds the pair and gives the contact
// law's force at the new positions, F = -K_n (2R - D), K_n = E R (SPEC 3.4).
// Written into the array instead, the list would not know of the pair (the
// caches assume that only the step moves DEs).
TEST(StepInvariants, ADeMovedFromOutsideTheStepMeetsItsNewNeighbours) {
  Simulation sim = test::empty_simulation();
  const double r = 0.01, young = sim.params.concrete.young_pa;
  sim.particles.add(Vec3(0, 0, 0), r, 2400, Material::Concrete, false);
  sim.particles.add(Vec3(1.0, 0, 0), r, 2400, Material::Concrete, false);
  sim.initialise();
  for (int s = 0; s < 3; ++s) sim.step();
  const InteractionStore& st = sim.interactions;
  ASSERT_EQ(st.size(), 0u);
  const double distance = 2 * r - 1e-5;  // 10 um of overlap with DE 1
  sim.move_particle(0, sim.particles.position[1] - Vec3(distance, 0, 0));
  sim.step();  // forces at the positions after the move
  ASSERT_EQ(st.size(), 1u);
  const double expected = -young * r * (2 * r - distance);
  EXPECT_NEAR(st.normal_force[0], expected, 1e-9 * std::fabs(expected));
  EXPECT_LT(sim.particles.velocity[0].x(), 0.0);  // pushed back along -x
  EXPECT_GT(sim.particles.velocity[1].x(), 0.0);
  EXPECT_THROW(sim.move_particle(2, Vec3::Zero()), std::out_of_range);
}

// The per-DE index: interactions of DE p as first are [first_offset[p], first_offset[p+1]),
// as second (with first in an earlier block) the entries of second_list, in increasing order,
// each with its first DE beside it in second_list_first.
void expect_index_matches(const InteractionStore& st, std::size_t n, std::size_t block) {
  ASSERT_EQ(st.first_offset.size(), n + 1);
  ASSERT_EQ(st.second_offset.size(), n + 1);
  ASSERT_EQ(st.first_offset[n], st.size());
  std::size_t crossing = 0;
  for (std::size_t k = 0; k < st.size(); ++k)
    if (st.first[k] / block < st.second[k] / block) ++crossing;
  ASSERT_EQ(st.second_list.size(), crossing);
  ASSERT_EQ(st.second_list_first.size(), crossing);
  for (std::size_t p = 0; p < n; ++p) {
    for (Index k = st.first_offset[p]; k < st.first_offset[p + 1]; ++k) {
      ASSERT_EQ(st.first[k], p);
    }
    for (Index e = st.second_offset[p]; e < st.second_offset[p + 1]; ++e) {
      ASSERT_EQ(st.second[st.second_list[e]], p);
      ASSERT_EQ(st.second_list_first[e], st.first[st.second_list[e]]);
      ASSERT_LT(st.first[st.second_list[e]] / block, p / block);
      if (e > st.second_offset[p]) {
        ASSERT_LT(st.second_list[e - 1], st.second_list[e]);
      }
    }
  }
}

TEST(StepInvariants, PerDeIndexMatchesTheStore) {
  Simulation sim = crushed_block();
  sim.initialise();
  for (int s = 0; s < 200; ++s) sim.step();
  const std::size_t n = sim.particles.size();
  expect_index_matches(sim.interactions, n, Simulation::force_block_size(n));
  // The same store indexed with blocks of 4 DEs, so that many pairs cross.
  InteractionStore st = sim.interactions;
  st.build_adjacency(sim.particles.size(), 4);
  EXPECT_GT(st.second_list.size(), st.size() / 2);
  expect_index_matches(st, sim.particles.size(), 4);
}

// By hand: about n / 32 rounded up to a power of two, from 64 to 1,024.
TEST(StepInvariants, ForceBlockFollowsTheDeCount) {
  EXPECT_EQ(Simulation::force_block_size(1), 64u);
  EXPECT_EQ(Simulation::force_block_size(2301), 128u);   // 2332 / 32 = 72 -> 128: 18 blocks
  EXPECT_EQ(Simulation::force_block_size(4096), 128u);   // 4127 / 32 = 128
  EXPECT_EQ(Simulation::force_block_size(4097), 256u);
  EXPECT_EQ(Simulation::force_block_size(20000), 1024u);  // 625 -> 1024
  EXPECT_EQ(Simulation::force_block_size(320000), 1024u);
}

// By hand: DEs 0..5 in blocks of 2 ({0,1}, {2,3}, {4,5}).
TEST(StepInvariants, SecondListHoldsThePairsFromEarlierBlocks) {
  InteractionStore st;
  st.push(0, 1, InteractionKind::Contact);  // same block
  st.push(0, 3, InteractionKind::Contact);  // crosses: DE 3 gets it
  st.push(1, 4, InteractionKind::Contact);  // crosses: DE 4
  st.push(2, 3, InteractionKind::Contact);  // same block
  st.push(3, 4, InteractionKind::Contact);  // crosses: DE 4
  st.push(4, 5, InteractionKind::Contact);  // same block
  st.build_adjacency(6, 2);
  EXPECT_EQ(st.second_offset, (std::vector<Index>{0, 0, 0, 0, 1, 3, 3}));
  EXPECT_EQ(st.second_list, (std::vector<Index>{1, 2, 4}));
  EXPECT_EQ(st.first_offset, (std::vector<Index>{0, 2, 3, 4, 5, 6, 6}));
}

}  // namespace
}  // namespace demcrete
