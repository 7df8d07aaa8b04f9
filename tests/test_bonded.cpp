// Bonded assemblies through the engine: a rebar bar pulled apart, the
// energy balance of bonded chains and blocks through plasticity and rupture, and
// the speed of a compression pulse along a bonded FCC bar.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/link_statistics.hpp"
#include "build/lattice.hpp"
#include "test_helpers.hpp"

namespace demcrete {
namespace {

// A DE whose z motion is prescribed (the clamped end layers of a uniaxial
// specimen, ParticleStore::fixed = kAxialPrescribed), linked along z to a fixed
// DE and given a lateral velocity: its z follows z0 - v t exactly while it moves
// across under the link's shear force, and the energy balance closes with the
// constraint's work (minus the power of the z force), undamped and damped (the
// damping must leave the prescribed axis alone).
TEST(Bonded, AxiallyPrescribedDEFollowsItsZAndMovesFreelyAcross) {
  for (double alpha : {0.0, 0.4}) {
    Simulation sim = test::empty_simulation();
    sim.params.simulation.cohesive = true;
    sim.params.simulation.damping = alpha;
    const double r = 0.01, v = 1e-3, lateral = 2e-3;
    sim.particles.add(Vec3(0, 0, 0), r, 2400, Material::Concrete, true);
    sim.particles.add(Vec3(0, 0, 2 * r), r, 2400, Material::Concrete, false, Vec3(lateral, 0, -v));
    sim.particles.fixed[1] = kAxialPrescribed;
    sim.initialise();
    ASSERT_EQ(sim.initial_link_count(), 1u);
    double worst = 0, x_max = 0, vx_min = 1e300;
    for (int s = 0; s < 1000; ++s) {
      sim.step();
      EXPECT_NEAR(sim.particles.position[1].z(), 2 * r - v * sim.time, 1e-12) << "step " << s;
      EXPECT_EQ(sim.particles.velocity[1].z(), -v);
      x_max = std::max(x_max, sim.particles.position[1].x());
      vx_min = std::min(vx_min, sim.particles.velocity[1].x());
      worst = std::max(worst, std::fabs(sim.energy_snapshot().balance_error()));
    }
    EXPECT_EQ(sim.particles.position[0], Vec3::Zero());
    // Across, it moved and the shear force turned it (an oscillation or, damped, a stop).
    EXPECT_GT(x_max, 0.1 * lateral * sim.dt);
    EXPECT_LT(vx_min, 0.5 * lateral);
    // The link is still elastic: its closure v t is below delta_1 = sigma_c1 S_int / K_n.
    EXPECT_LT(v * sim.time, sim.params.concrete.sigma_c1_pa * kPi * r * r / (sim.params.concrete.young_pa * r));
    EXPECT_LT(sim.interactions.normal_force[0], 0.0);
    std::printf("[ measured ] alpha %.1f: largest |balance error| %.2e over %.3g s, x max %.3g m\n", alpha, worst,
                sim.time, x_max);
    // Undamped the ledger is exact to rounding; damped, its mid-step velocity
    // estimate leaves ~1e-4 (the other damped tests allow 1e-2).
    EXPECT_LT(worst, alpha == 0.0 ? 1e-6 : 1e-3);
  }
}

// A rebar bar of 20 steel DEs (r = 5 mm, edge to edge) pulled at both ends at
// constant speed, damped (quasi-static): every link carries the bar force, which
// rises on K_n = E_s R_avg up to F_y = sigma_y pi r^2, then follows the small
// hardening slope h K_n (h = 1 %, which keeps the plastic flow uniform along the
// bar instead of localising in one link), and the bar breaks when its links open
// past eps_u D_init (SPEC 3.6).
TEST(Bonded, RebarBarYieldsAtFyAndBreaksAtRuptureStrain) {
  Simulation sim = test::empty_simulation();
  sim.params.simulation.cohesive = true;
  sim.params.simulation.damping = 0.7;
  sim.params.steel.hardening_ratio = 0.01;
  const double r = 0.005, v = 0.2;
  const int n = 20;
  for (int i = 0; i < n; ++i) {
    const bool end = i == 0 || i == n - 1;
    const Vec3 velocity = end ? Vec3(i == 0 ? -v : v, 0, 0) : Vec3::Zero();
    sim.particles.add(Vec3(2 * r * i, 0, 0), r, 7850, Material::Steel, end, velocity);
  }
  sim.initialise();
  ASSERT_EQ(sim.initial_link_count(), static_cast<std::size_t>(n - 1));
  for (std::size_t k = 0; k < sim.interactions.size(); ++k)
    ASSERT_EQ(sim.interactions.history[k].kind, InteractionKind::SteelLink);
  const double f_y = 500e6 * kPi * r * r;
  const double d_init = 2 * r;
  double force_at_yield = 0, force_at_half_strain = 0;
  double elongation_at_break = -1;
  while (sim.time < 0.2 && elongation_at_break < 0) {
    sim.step();
    const double elongation = (sim.particles.position[n - 1].x() - sim.particles.position[0].x()) - (n - 1) * d_init;
    double bar_force = 1e300;  // the weakest link's tension
    bool broken = false;
    for (std::size_t k = 0; k < sim.interactions.size(); ++k) {
      bar_force = std::min(bar_force, sim.interactions.normal_force[k]);
      broken = broken || is_broken_link(sim.interactions.history[k]);
    }
    if (broken) {
      elongation_at_break = elongation;
      break;
    }
    const double mean_strain = elongation / ((n - 1) * d_init);
    if (force_at_yield == 0 && mean_strain > 0.01) force_at_yield = bar_force;
    if (force_at_half_strain == 0 && mean_strain > 0.05) force_at_half_strain = bar_force;
  }
  ASSERT_GT(elongation_at_break, 0);
  std::printf("[ measured ] F_y %.5g N: force at 1 %% strain %.5g N, at 5 %% %.5g N; mean strain at rupture %.4f\n", f_y,
              force_at_yield, force_at_half_strain, elongation_at_break / ((n - 1) * d_init));
  // On the hardening line F = F_y + H u_p, H = K_n h/(1 - h), u_p = u - F/K_n per link.
  const double kn = 200e9 * r, h = kn * 0.01 / 0.99;
  auto hardening_force = [&](double mean_strain) {
    const double u = mean_strain * d_init;
    return (f_y + h * u) / (1.0 + h / kn);
  };
  EXPECT_NEAR(force_at_yield, hardening_force(0.01), 0.02 * f_y);
  EXPECT_NEAR(force_at_half_strain, hardening_force(0.05), 0.02 * f_y);
  // Uniform plastic flow: the bar breaks at an average strain of eps_u.
  EXPECT_NEAR(elongation_at_break / ((n - 1) * d_init), 0.10, 0.005);
}

struct BalanceCase {
  const char* name;
  bool block;
  double speed;  // m/s, of the moving end
};

class BondedEnergy : public ::testing::TestWithParam<BalanceCase> {};

// Undamped bonded assemblies driven hard through hardening, softening and
// rupture: kinetic + elastic + plastic + rupture + friction = initial + work,
// within 1 %.
TEST_P(BondedEnergy, BalanceClosesThroughPlasticityAndRupture) {
  const BalanceCase c = GetParam();
  Simulation sim = test::empty_simulation();
  sim.params.simulation.cohesive = true;
  sim.params.concrete.interaction_range = 1.2;
  const double r = 0.005;
  if (!c.block) {
    // A chain of 12 DEs, ends pulled apart: tension, softening, rupture.
    for (int i = 0; i < 12; ++i) {
      const bool end = i == 0 || i == 11;
      sim.particles.add(Vec3(2 * r * i, 0, 0), r, 2400, Material::Concrete, end,
                        end ? Vec3(i == 0 ? -c.speed : c.speed, 0.2 * c.speed, 0) : Vec3::Zero());
    }
  } else {
    // An FCC block crushed between a clamped bottom layer and a top layer moving down,
    // then its top pulled off: compaction (BC, CD), unloading, tension, rupture.
    const std::vector<Vec3> centres = fcc_block({0.06, 0.06, 0.08}, r);
    double z_max = 0;
    for (const Vec3& x : centres) z_max = std::max(z_max, x.z());
    for (const Vec3& x : centres) {
      const bool bottom = x.z() < 1.5 * r, top = x.z() > z_max - 0.5 * r;
      sim.particles.add(x, r, 2400, Material::Concrete, bottom || top, top ? Vec3(0, 0, -c.speed) : Vec3::Zero());
    }
  }
  sim.initialise();
  const std::size_t n = sim.particles.size();
  double worst = 0;
  for (int s = 0; s < 6000; ++s) {
    if (c.block && s == 3000)
      for (std::size_t p = 0; p < n; ++p)
        if (sim.particles.fixed[p] && sim.particles.velocity[p].z() < 0) sim.particles.velocity[p].z() = c.speed;
    sim.step();
    if (s % 20 == 0) worst = std::max(worst, std::fabs(sim.energy_snapshot().balance_error()));
  }
  const LinkStatistics st = link_statistics(sim);
  EXPECT_GT(st.broken, 0u) << c.name;
  EXPECT_GT(sim.energy.rupture, 0.0);
  EXPECT_GT(sim.energy.plastic, 0.0);
  if (c.block) {
    EXPECT_GT(st.ever_hardened, 0u);
  }
  EXPECT_LT(worst, 0.01) << c.name;
  std::printf("[ measured ] %s: largest |balance error| %.2e, plastic %.3g J, rupture %.3g J, broken %zu of %zu\n", c.name,
              worst, sim.energy.plastic, sim.energy.rupture, st.broken, st.initial_cohesive);
}

INSTANTIATE_TEST_SUITE_P(ChainAndBlock, BondedEnergy,
                         ::testing::Values(BalanceCase{"chain", false, 0.3}, BalanceCase{"block", true, 5.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// A long, slender bonded FCC bar: a compression pulse travels at sqrt(E_bar / rho),
// with E_bar measured quasi-statically on the same bar and rho its bulk density.
TEST(Bonded, CompressionPulseTravelsAtBarWaveSpeed) {
  const double r = 0.005, length = 0.5, width = 0.03;
  auto make_bar = [&](double damping) {
    Simulation sim = test::empty_simulation();
    sim.params.simulation.cohesive = true;
    sim.params.simulation.damping = damping;
    sim.params.concrete.interaction_range = 1.2;
    for (const Vec3& x : fcc_block({length, width, width}, r)) sim.particles.add(x, r, 2400, Material::Concrete, false);
    return sim;
  };
  // Quasi-static modulus: clamp the left end layer, move the right end layer by a
  // small strain, relax with damping, and read the reaction on the clamped layer.
  Simulation stat = make_bar(0.8);
  double x_min = 1e300, x_max = -1e300;
  for (const Vec3& x : stat.particles.position) {
    x_min = std::min(x_min, x.x());
    x_max = std::max(x_max, x.x());
  }
  const double strain = 1e-5, gauge = x_max - x_min;
  const double pull_steps = 2000;
  stat.initialise();
  const double pull_speed = strain * gauge / (pull_steps * stat.dt);
  for (std::size_t p = 0; p < stat.particles.size(); ++p) {
    if (stat.particles.position[p].x() < x_min + 0.5 * r) stat.particles.fixed[p] = 1;
    if (stat.particles.position[p].x() > x_max - 0.5 * r) {
      stat.particles.fixed[p] = 1;
      stat.particles.velocity[p] = Vec3(pull_speed, 0, 0);
    }
  }
  for (int s = 0; s < pull_steps; ++s) stat.step();
  for (std::size_t p = 0; p < stat.particles.size(); ++p)
    if (stat.particles.fixed[p]) stat.particles.velocity[p].setZero();
  for (int s = 0; s < 8000; ++s) stat.step();
  double reaction = 0, mass = 0;
  for (std::size_t p = 0; p < stat.particles.size(); ++p) {
    if (stat.particles.fixed[p] && stat.particles.position[p].x() < x_min + 0.5 * r) reaction += stat.particles.force[p].x();
    mass += stat.particles.mass[p];
  }
  const double area = width * width;  // the bar's envelope: the same area in E_bar and rho
  const double e_bar = reaction / area / strain;
  const double rho_bulk = mass / (area * length);
  const double c_expected = std::sqrt(e_bar / rho_bulk);
  ASSERT_GT(e_bar, 1e9);

  // Pulse: the left end layer pushed at a small constant speed; time the front
  // (half the driving speed) between two slices of the bar.
  Simulation dyn = make_bar(0.0);
  dyn.initialise();
  const double v0 = 0.01;
  for (std::size_t p = 0; p < dyn.particles.size(); ++p)
    if (dyn.particles.position[p].x() < x_min + 0.5 * r) {
      dyn.particles.fixed[p] = 1;
      dyn.particles.velocity[p] = Vec3(v0, 0, 0);
    }
  const double x1 = x_min + 0.25 * gauge, x2 = x_min + 0.75 * gauge;
  auto slice_velocity = [&](double x) {
    double sum = 0;
    int count = 0;
    for (std::size_t p = 0; p < dyn.particles.size(); ++p)
      if (std::fabs(dyn.particles.position[p].x() - x) < 2 * r) {
        sum += dyn.particles.velocity[p].x();
        ++count;
      }
    return sum / count;
  };
  double t1 = -1, t2 = -1;
  while (t2 < 0 && dyn.time < 4 * length / c_expected) {
    dyn.step();
    if (t1 < 0 && slice_velocity(x1) > 0.5 * v0) t1 = dyn.time;
    if (t2 < 0 && slice_velocity(x2) > 0.5 * v0) t2 = dyn.time;
  }
  ASSERT_GT(t2, t1);
  ASSERT_GT(t1, 0);
  const double c_measured = (x2 - x1) / (t2 - t1);
  std::printf("[ measured ] E_bar %.4g Pa, rho_bulk %.4g kg/m3, sqrt(E/rho) %.5g m/s, pulse %.5g m/s, ratio %.4f\n",
              e_bar, rho_bulk, c_expected, c_measured, c_measured / c_expected);
  EXPECT_NEAR(c_measured / c_expected, 1.0, 0.10) << "E_bar " << e_bar << " Pa, rho " << rho_bulk << " kg/m3, c "
                                                   << c_measured << " vs " << c_expected << " m/s";
}

// An edge of one diameter holds one DE, a hair less holds none, on any axis; and
// the test without placing agrees with the placed block.
TEST(Lattice, FccBlockHoldsOneIffAnEdgeTakesADiameter) {
  const double r = 0.005;
  EXPECT_TRUE(fcc_block_holds_one({2 * r, 2 * r, 2 * r}, r));
  EXPECT_EQ(fcc_block({2 * r, 2 * r, 2 * r}, r).size(), 1u);
  for (int d = 0; d < 3; ++d) {
    std::array<double, 3> size{0.06, 0.06, 0.06};
    size[d] = 2 * r * (1 - 1e-6);
    EXPECT_FALSE(fcc_block_holds_one(size, r)) << "axis " << d;
    EXPECT_TRUE(fcc_block(size, r).empty()) << "axis " << d;
  }
  for (const double edge : {0.0099, 0.01, 0.0101, 0.02, 0.06})
    EXPECT_EQ(fcc_block_holds_one({0.06, edge, 0.06}, r), !fcc_block({0.06, edge, 0.06}, r).empty()) << edge;
}

}  // namespace
}  // namespace demcrete
