// SPEC 3.6: the rebar link law against values worked out by hand. Link between
// two bar DEs of radius 5 mm placed edge to edge (D_init = 10 mm), steel defaults
// E_s = 200 GPa, sigma_y = 500 MPa, eps_u = 0.10.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "laws/steel_law.hpp"

namespace demcrete {
namespace {

constexpr double kBarRadius = 0.005;
constexpr double kDInit = 0.01;

struct Hand {
  double kn = 200e9 * 0.005;                    // E_s R_avg = 1e9 N/m
  double fy = 500e6 * kPi * 0.005 * 0.005;      // sigma_y pi r^2 = 12500 pi N = 39270 N
  double uy = 12500 * kPi / 1e9;                // F_y/K_n = 1.25 pi 1e-5 m
  double rupture = 0.10 * 0.01;                 // eps_u D_init = 1e-3 m
  double ks = 1e9 / (2 * (1 + 0.3));            // G/E K_n = 3.846e8 N/m
  double kr = 1e9 * 0.005 * 0.005 / 4;          // K_n r^2/4 = 6250 N m/rad
  double shear_limit = 12500 * kPi / std::sqrt(3.0);     // F_y/sqrt(3) = 22672 N
  double moment_limit = 500e6 * 4.0 / 3.0 * 1.25e-7;     // 4/3 sigma_y r^3 = 83.33 N m
};

void expect_force(double actual, double expected) {
  EXPECT_NEAR(actual, expected, 1e-9 * std::max(std::abs(expected), 1.0)) << "expected " << expected;
}

SteelLinkConstants bar_link(double hardening_ratio = 0.0) {
  SteelParams p;
  p.young_pa = 200e9;
  p.yield_pa = 500e6;
  p.rupture_strain = 0.10;
  p.hardening_ratio = hardening_ratio;
  return steel_link_constants(kBarRadius, kBarRadius, kDInit, p);
}

TEST(SteelLaw, Constants) {
  const Hand hand;
  const auto c = bar_link();
  expect_force(c.normal_stiffness, hand.kn);
  expect_force(c.yield_force, hand.fy);
  expect_force(c.rupture_opening * 1e9, hand.rupture * 1e9);
  expect_force(c.shear_stiffness, hand.ks);
  expect_force(c.rolling_stiffness, hand.kr);
  expect_force(c.shear_limit, hand.shear_limit);
  expect_force(c.moment_limit * 1e6, hand.moment_limit * 1e6);
  // The bar's own axial stiffness E_s A / L = 200e9 pi 25e-6 / 0.01 = 1.571e9 N/m:
  // K_n = E_s R_avg is 2/pi of it (docs/model-laws.md).
  const double bar_stiffness = 200e9 * kPi * 0.005 * 0.005 / 0.01;
  EXPECT_NEAR(c.normal_stiffness / bar_stiffness, 2.0 / kPi, 1e-12);
}

TEST(SteelLaw, YieldsAtFyUnloadsElasticallyAndBreaksAtEpsU) {
  const Hand hand;
  const auto c = bar_link();
  LinkHistory h;
  h.d_init = kDInit;
  expect_force(steel_normal_force(c, h, hand.uy / 2), hand.fy / 2);  // elastic, 6250 pi N
  EXPECT_EQ(h.state, LinkState::Elastic);
  expect_force(steel_normal_force(c, h, 2 * hand.uy), hand.fy);       // plateau
  EXPECT_EQ(h.state, LinkState::Plastic);
  EXPECT_NEAR(h.max_closure, hand.uy, 1e-12 * hand.uy);               // u_p = 2 u_y - u_y
  expect_force(steel_normal_force(c, h, 1.5 * hand.uy), hand.fy / 2);  // K_n (1.5 - 1) u_y
  EXPECT_EQ(h.state, LinkState::Plastic);  // has yielded: stays "plastic"
  // Compression yield, symmetric: at u = -0.5 u_y, F = -F_y and u_p = u + u_y = 0.5 u_y.
  expect_force(steel_normal_force(c, h, -0.5 * hand.uy), -hand.fy);
  EXPECT_NEAR(h.max_closure, 0.5 * hand.uy, 1e-12 * hand.uy);
  // Pulled to just below eps_u D_init: on the tension plateau; just past it: broken.
  expect_force(steel_normal_force(c, h, 0.999 * hand.rupture), hand.fy);
  EXPECT_NEAR(h.max_closure, 0.999 * hand.rupture - hand.uy, 1e-12 * hand.rupture);
  EXPECT_EQ(steel_normal_force(c, h, 1.001 * hand.rupture), 0.0);
  EXPECT_EQ(h.state, LinkState::Broken);
  EXPECT_EQ(steel_normal_force(c, h, 0.0), 0.0);
  EXPECT_EQ(h.state, LinkState::Broken);
}

TEST(SteelLaw, RuptureUsesTotalOpeningEvenWhenElastic) {
  // A link that jumps straight past eps_u D_init breaks without yielding first.
  const Hand hand;
  const auto c = bar_link();
  LinkHistory h;
  EXPECT_EQ(steel_normal_force(c, h, 1.01 * hand.rupture), 0.0);
  EXPECT_EQ(h.state, LinkState::Broken);
}

TEST(SteelLaw, LinearHardeningAndBauschinger) {
  const Hand hand;
  const auto c = bar_link(0.01);  // post-yield tangent 0.01 K_n = 1e7 N/m
  LinkHistory h;
  const double top = hand.fy + 1e7 * (3 * hand.uy - hand.uy);  // F at u = 3 u_y
  expect_force(steel_normal_force(c, h, 3 * hand.uy), top);
  // Elastic unloading with K_n, over an elastic range of 2 F_y (kinematic hardening).
  expect_force(steel_normal_force(c, h, 3 * hand.uy - 1e-5), top - 1e9 * 1e-5);
  const double reverse_yield_u = 3 * hand.uy - 2 * hand.fy / 1e9;  // F = top - 2 F_y
  expect_force(steel_normal_force(c, h, reverse_yield_u), top - 2 * hand.fy);
  // Past it, the reverse branch has the tangent 0.01 K_n too.
  expect_force(steel_normal_force(c, h, reverse_yield_u - 1e-5), top - 2 * hand.fy - 1e7 * 1e-5);
}

TEST(SteelLaw, ForceContinuousThroughYieldAndReversal) {
  const Hand hand;
  const auto c = bar_link();
  LinkHistory h;
  double u = 0.0, force = 0.0, worst = 0.0;
  auto walk = [&](double target) {
    const int n = 20000;
    const double start = u;
    for (int k = 1; k <= n; ++k) {
      const double next = start + (target - start) * k / n;
      const double next_force = steel_normal_force(c, h, next);
      worst = std::max(worst, std::abs(next_force - force) / (hand.kn * std::abs(next - u)));
      u = next;
      force = next_force;
    }
  };
  walk(5 * hand.uy);
  walk(-5 * hand.uy);
  walk(2 * hand.uy);
  EXPECT_LE(worst, 1.0 + 1e-6);
  expect_force(force, hand.fy);  // on the tension plateau again
}

TEST(SteelLaw, EnergyElasticCycleAndPlasticDissipation) {
  const Hand hand;
  const auto c = bar_link();
  LinkHistory h;
  double u = 0.0, force = 0.0, work = 0.0, worst_gap = 0.0;
  auto walk = [&](double target, bool elastic) {
    const int n = 1000;
    const double start = u;
    for (int k = 1; k <= n; ++k) {
      const double next = start + (target - start) * k / n;
      const double next_force = steel_normal_force(c, h, next);
      work += 0.5 * (force + next_force) * (next - u);
      u = next;
      force = next_force;
      if (elastic) worst_gap = std::max(worst_gap, std::abs(work - steel_stored_energy(c, h, u)));
    }
  };
  const double scale = 0.5 * hand.fy * hand.uy;  // 0.77 J
  walk(0.9 * hand.uy, true);
  walk(-0.9 * hand.uy, true);
  walk(0.0, true);
  EXPECT_LE(worst_gap, 1e-9 * scale);
  EXPECT_NEAR(work, 0.0, 1e-9 * scale);
  // Load to 2 u_y (through the yield point, a waypoint) and unload to F = 0 at
  // u = u_y: the parallelogram F_y u_y is dissipated.
  walk(hand.uy, false);
  walk(2 * hand.uy, false);
  EXPECT_NEAR(steel_stored_energy(c, h, u), 0.5 * hand.fy * hand.uy, 1e-9 * scale);
  walk(hand.uy, false);
  EXPECT_NEAR(steel_stored_energy(c, h, u), 0.0, 1e-9 * scale);
  EXPECT_NEAR(work, hand.fy * hand.uy, 1e-9 * scale);
}

TEST(SteelLaw, ShearAndMomentLimits) {
  const Hand hand;
  const auto c = bar_link();
  Vec3 shear = Vec3::Zero(), moment = Vec3::Zero();
  // Elastic: -K_s 2e-5 = -7692 N and -k_r 0.01 = -62.5 N m.
  auto out = steel_shear_moment(c, shear, moment, Vec3(2e-5, 0, 0), Vec3(0, 0.01, 0));
  EXPECT_FALSE(out.slid);
  expect_force(shear.x(), -hand.ks * 2e-5);
  expect_force(moment.y(), -62.5);
  // Trial -K_s 1e-4 = -38462 N and -125 N m: scaled to the limits.
  out = steel_shear_moment(c, shear, moment, Vec3(8e-5, 0, 0), Vec3(0, 0.01, 0));
  EXPECT_TRUE(out.slid);
  EXPECT_FALSE(out.cohesion_lost);  // a rebar link breaks only by elongation
  expect_force(shear.x(), -hand.shear_limit);
  expect_force(moment.y() * 1e6, -hand.moment_limit * 1e6);
  const double trial_shear = hand.ks * 1e-4;
  expect_force(out.sliding_dissipated * 1e6,
               hand.shear_limit * (trial_shear - hand.shear_limit) / hand.ks * 1e6);
  expect_force(out.moment_dissipated * 1e6, hand.moment_limit * (125.0 - hand.moment_limit) / hand.kr * 1e6);
}

}  // namespace
}  // namespace demcrete
