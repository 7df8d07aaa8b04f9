// Engine physics against hand-worked solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_helpers.hpp"

namespace demcrete {
namespace {

using test::empty_simulation;
using test::plane;

// Two equal spheres, head-on, no damping: a linear spring of stiffness
// K_n = E * R_avg between masses m gives a half period pi * sqrt(m_eff / K_n),
// m_eff = m/2, restitution 1, and momentum is conserved exactly.
TEST(EnginePhysics, HeadOnCollisionDurationRestitutionMomentum) {
  Simulation sim = empty_simulation();
  sim.params.simulation.dt_safety = 0.01;
  const double r = 0.01, v0 = 1.0;
  sim.particles.add(Vec3(-0.0105, 0, 0), r, 2400, Material::Concrete, false, Vec3(v0, 0, 0));
  sim.particles.add(Vec3(0.0105, 0, 0), r, 2400, Material::Concrete, false, Vec3(-v0, 0, 0));
  sim.initialise();
  const double m = sim.particles.mass[0];
  const double kn = 30e9 * r;
  const double expected_duration = kPi * std::sqrt(0.5 * m / kn);
  ASSERT_LT(sim.dt, expected_duration / 200);  // enough resolution for a 1 % check

  double contact_start = -1, contact_end = -1;
  for (int s = 0; s < 200000 && contact_end < 0; ++s) {
    sim.step();
    const double gap = (sim.particles.position[1] - sim.particles.position[0]).norm() - 2 * r;
    if (gap < 0 && contact_start < 0) contact_start = sim.time;
    if (gap >= 0 && contact_start >= 0) contact_end = sim.time;
  }
  ASSERT_GT(contact_end, 0);
  EXPECT_NEAR(contact_end - contact_start, expected_duration, 0.01 * expected_duration);
  const double v_after = sim.particles.velocity[1].x() - sim.particles.velocity[0].x();
  EXPECT_NEAR(v_after / (2 * v0), 1.0, 0.005);  // coefficient of restitution
  const Vec3 momentum = m * (sim.particles.velocity[0] + sim.particles.velocity[1]);
  EXPECT_LT(momentum.norm(), 1e-15 * m * v0);
  EXPECT_LT(std::fabs(sim.particles.angular_velocity[0].norm()), 1e-12);
}

// A sphere on a wall under gravity, with damping, settles where K_n g = m g,
// K_n = E R (SPEC 3.7).
TEST(EnginePhysics, SphereRestingOnWallSettlesAtStaticOverlap) {
  Simulation sim = empty_simulation(1e8);
  sim.params.simulation.damping = 0.3;
  sim.params.simulation.gravity = Vec3(0, 0, -9.81);
  const double r = 0.01;
  sim.particles.add(Vec3(0, 0, r), r, 2400, Material::Concrete, false);
  sim.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ()));
  sim.initialise();
  for (int s = 0; s < 20000; ++s) sim.step();
  const double m = sim.particles.mass[0];
  const double expected = m * 9.81 / (1e8 * r);
  const double overlap = r - sim.particles.position[0].z();
  EXPECT_NEAR(overlap, expected, 0.01 * expected);
}

// Free fall from rest: z(t) = -g t^2 / 2.
TEST(EnginePhysics, FreeFall) {
  Simulation sim = empty_simulation();
  sim.params.simulation.gravity = Vec3(0, 0, -9.81);
  sim.particles.add(Vec3::Zero(), 0.01, 2400, Material::Concrete, false);
  sim.initialise();
  sim.dt = 1e-4;
  for (int s = 0; s < 5000; ++s) sim.step();
  const double t = sim.time;
  EXPECT_NEAR(sim.particles.position[0].z(), -0.5 * 9.81 * t * t, 1e-3 * 0.5 * 9.81 * t * t);
  EXPECT_DOUBLE_EQ(sim.particles.position[0].x(), 0.0);
}

// A sphere launched sliding without spin on a frictional wall: friction
// decelerates it and spins it up until v = omega R, which happens at 5/7 of
// the initial speed (I = 2/5 m R^2), whatever the friction coefficient.
TEST(EnginePhysics, SlidingSphereEndsRollingAtFiveSevenths) {
  Simulation sim = empty_simulation(1e7);
  const double g = 9.81, r = 0.01, v0 = 1.0;
  sim.params.simulation.gravity = Vec3(0, 0, -g);
  sim.params.simulation.dt_safety = 0.2;
  sim.particles.add(Vec3(0, 0, r), r, 2400, Material::Concrete, false, Vec3(v0, 0, 0));
  const double m = sim.particles.mass[0];
  sim.particles.position[0].z() = r - m * g / (1e7 * r);  // start at the static overlap: no bounce
  sim.walls.push_back(plane(Vec3::Zero(), Vec3::UnitZ(), 30.0));
  sim.initialise();
  const double mu = std::tan(deg_to_rad(30.0));
  const double t_roll = 2.0 * v0 / (7.0 * mu * g);
  double v_sum = 0, w_sum = 0;
  int samples = 0;
  while (sim.time < 3 * t_roll) {
    sim.step();
    if (sim.time > 2 * t_roll) {  // average out the small stick oscillation of the shear spring
      v_sum += sim.particles.velocity[0].x();
      w_sum += sim.particles.angular_velocity[0].y();
      ++samples;
    }
  }
  const double v_final = v_sum / samples, w_final = w_sum / samples;
  EXPECT_NEAR(v_final, 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  EXPECT_NEAR(w_final * r, v_final, 0.01 * v_final);  // rolling without slip
}

// An undamped elastic random packing: polydisperse DEs on a jittered lattice,
// overlapping their neighbours, squeezed by six walls, with random velocities.
// Kinetic + elastic + friction dissipation stays equal to the initial energy
// within 0.5 % over 10,000 steps (default time step).
class EnergyConservation : public ::testing::TestWithParam<double> {};

TEST_P(EnergyConservation, DenseRandomPackingOverTenThousandSteps) {
  const double friction_deg = GetParam();
  Simulation sim = empty_simulation(1e8);
  sim.params.concrete.friction_deg = friction_deg;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = 7;
  const double a = 0.01;  // lattice spacing; radii up to 0.56 a overlap the neighbours
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 jitter = Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * 0.01 * a;
        const double r = a * (0.495 + 0.015 * u01(rng));
        const Vec3 v = Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * 0.2;
        const Vec3 w = Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * 20.0;
        sim.particles.add(Vec3(i + 0.5, j + 0.5, k + 0.5) * a + jitter, r, 2400, Material::Concrete, false, v, w);
      }
  const double box = n * a;
  for (int d = 0; d < 3; ++d) {
    sim.walls.push_back(plane(Vec3::Constant(0.03 * a), Vec3::Unit(d), friction_deg));
    sim.walls.push_back(plane(Vec3::Constant(box - 0.03 * a), -Vec3::Unit(d), friction_deg));
  }
  sim.initialise();
  const EnergySnapshot start = sim.energy_snapshot();
  ASSERT_GT(start.elastic, 0.1 * start.kinetic);  // a packing: contacts carry energy from the start
  double worst = 0;
  for (int s = 0; s < 10000; ++s) {
    sim.step();
    if (s % 50 == 0) worst = std::max(worst, std::fabs(sim.energy_snapshot().balance_error()));
  }
  EXPECT_LT(worst, 0.005);
  EXPECT_GT(sim.rebuild_count, 1);  // the Verlet list was rebuilt along the way
  if (friction_deg > 0) EXPECT_GT(sim.energy.friction, 0.01 * start.initial_total);
  else EXPECT_EQ(sim.energy.friction, 0.0);
}

INSTANTIATE_TEST_SUITE_P(FrictionlessAndFrictional, EnergyConservation, ::testing::Values(0.0, 30.0));

// Binary collisions of free DEs (a granular gas): each contact starts between two
// steps, an O(dt / contact time) error, so the balance closes within 0.5 % once
// contacts are resolved by ~100 steps.
TEST(EnginePhysics, GranularGasEnergyBalanceWithResolvedContacts) {
  Simulation sim = empty_simulation(1e8);
  sim.params.concrete.friction_deg = 30;
  sim.params.simulation.dt_safety = 0.02;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double box = 0.1, r_min = 0.004, r_max = 0.008;
  while (sim.particles.size() < 150) {
    const double r = r_min + (r_max - r_min) * u01(rng);
    const Vec3 x = Vec3(r + (box - 2 * r) * u01(rng), r + (box - 2 * r) * u01(rng), r + (box - 2 * r) * u01(rng));
    bool free = true;
    for (std::size_t p = 0; p < sim.particles.size() && free; ++p)
      free = (sim.particles.position[p] - x).norm() > sim.particles.radius[p] + r;
    if (free) sim.particles.add(x, r, 2400, Material::Concrete, false, Vec3(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * 2.0);
  }
  for (int d = 0; d < 3; ++d) {
    sim.walls.push_back(plane(Vec3::Zero(), Vec3::Unit(d), 30));
    sim.walls.push_back(plane(Vec3::Constant(box), -Vec3::Unit(d), 30));
  }
  sim.initialise();
  double worst = 0;
  for (int s = 0; s < 20000; ++s) {
    sim.step();
    if (s % 100 == 0) worst = std::max(worst, std::fabs(sim.energy_snapshot().balance_error()));
  }
  EXPECT_LT(worst, 0.005);
  EXPECT_GT(sim.energy.friction, 0.0);
}

// Momentum of an isolated set is conserved to round-off (no walls, no gravity).
TEST(EnginePhysics, IsolatedSetConservesMomentum) {
  Simulation sim = empty_simulation(1e8);
  sim.params.concrete.friction_deg = 30;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        sim.particles.add(Vec3(i, j, k) * 0.0195, 0.01, 2400, Material::Concrete, false, Vec3(u(rng), u(rng), u(rng)),
                          Vec3(u(rng), u(rng), u(rng)) * 10.0);
  sim.initialise();
  auto momentum = [&]() {
    Vec3 p = Vec3::Zero();
    for (std::size_t q = 0; q < sim.particles.size(); ++q) p += sim.particles.mass[q] * sim.particles.velocity[q];
    return p;
  };
  const Vec3 p0 = momentum();
  for (int s = 0; s < 2000; ++s) sim.step();
  const double scale = sim.particles.mass[0] * 64;
  EXPECT_LT((momentum() - p0).norm(), 1e-12 * scale);
}

}  // namespace
}  // namespace demcrete
