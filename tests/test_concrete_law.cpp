// SPEC 3.1-3.3, 3.5: the concrete link law against values worked out by hand
// from the SPEC formulas. Every expected value below is written as the SPEC
// arithmetic on the parameters of reference_params(), never copied from the
// program's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "laws/concrete_law.hpp"

namespace demcrete {
namespace {

// Two DEs of radius 1 cm at contact (D_init = 2 cm), round parameters.
ConcreteParams reference_params() {
  ConcreteParams p;
  p.law = ConcreteLaw::Hardening;
  p.young_pa = 30e9;
  p.ks_over_kn = 0.2;
  p.cohesion_pa = 4e6;
  p.friction_deg = 30.0;
  p.softening = 5.0;       // zeta
  p.tension_ratio = 0.1;   // gamma_t
  p.zeta1 = 10.0;
  p.zeta2 = 0.4;
  p.sigma_c1_pa = 30e6;
  p.eps_c2 = 0.05;
  p.unload_ratio = 2.0;    // kappa_u
  p.rolling_stiffness = 1.0;
  p.moment_limit = 0.1;    // eta
  p.shear_breaks_link = true;
  return p;
}
constexpr double kR = 0.01;
constexpr double kDInit = 0.02;

// The hand values of SPEC 3 for reference_params(), r1 = r2 = 1 cm, D_init = 2 cm.
struct Hand {
  double r_avg = (0.01 + 0.01) / 2;                    // 0.01 m
  double section = kPi * (0.01 * 0.01 + 0.01 * 0.01) / 2;  // pi 1e-4 m^2
  double kn = 30e9 * 0.01;                             // E R_avg = 3e8 N/m
  double ks = 0.2 * 3e8;                               // 6e7 N/m
  double kr = 1.0 * 6e7 * 0.01 * 0.01;                 // beta_r K_s R_avg^2 = 6e3 N m/rad
  double fc1 = 30e6 * kPi * 1e-4;                      // sigma_c1 S_int = 3000 pi N
  double delta1 = 3000 * kPi / 3e8;                    // F_c1/K_n = pi 1e-5 m
  double delta2 = 0.05 * 0.02;                         // eps_c2 D_init = 1e-3 m
  double k_bc = 3e8 / 10;                              // K_n/zeta1 = 3e7 N/m
  double k_cd = 3e8 / 0.4;                             // K_n/zeta2 = 7.5e8 N/m
  double fc2 = 3000 * kPi + 3e7 * (1e-3 - kPi * 1e-5); // = 2700 pi + 3e4 N
  double ku = 2.0 * 3e8;                               // kappa_u K_n = 6e8 N/m (when it wins the max)
  double ftmax = 0.1 * 3000 * kPi;                     // gamma_t F_c1 = 300 pi N
  double wt = 300 * kPi / 3e8;                         // pi 1e-6 m
  double wr = kPi * 1e-6 * (1 + 5);                    // 6 pi 1e-6 m
  double k_soft = 3e8 / 5;                             // K_n/zeta = 6e7 N/m
  double cohesion = 4e6 * kPi * 1e-4;                  // C S_int = 400 pi N
  double tan_phi = 1.0 / std::sqrt(3.0);               // tan 30 deg
};

void expect_force(double actual, double expected) {
  EXPECT_NEAR(actual, expected, 1e-9 * std::max(std::abs(expected), 1.0)) << "expected " << expected;
}

ConcreteLinkConstants reference_link(const ConcreteParams& p = reference_params()) {
  return concrete_link_constants(kR, kR, kDInit, p);
}

TEST(ConcreteLaw, ConstantsFollowSpec3) {
  const Hand hand;
  const auto c = reference_link();
  expect_force(c.mean_radius * 1e6, hand.r_avg * 1e6);
  expect_force(c.section * 1e8, hand.section * 1e8);
  expect_force(c.normal_stiffness, hand.kn);
  expect_force(c.shear_stiffness, hand.ks);
  expect_force(c.rolling_stiffness, hand.kr);
  expect_force(c.yield_force, hand.fc1);
  expect_force(c.yield_closure * 1e9, hand.delta1 * 1e9);
  expect_force(c.compaction_closure * 1e9, hand.delta2 * 1e9);
  expect_force(c.compaction_force, hand.fc2);
  expect_force(c.tensile_strength, hand.ftmax);
  expect_force(c.tensile_opening * 1e12, hand.wt * 1e12);
  expect_force(c.rupture_opening * 1e12, hand.wr * 1e12);
  expect_force(c.shear_cohesion, hand.cohesion);
  expect_force(c.tan_friction * 1e6, hand.tan_phi * 1e6);
  // Two different radii: R_avg = 1.5 cm, S_int = pi (1 + 4) 1e-4 / 2.
  const auto mixed = concrete_link_constants(0.01, 0.02, 0.03, reference_params());
  expect_force(mixed.normal_stiffness, 30e9 * 0.015);
  expect_force(mixed.yield_force, 30e6 * kPi * 5e-4 / 2);
}

TEST(ConcreteLaw, CompressionEnvelopeAbBcCd) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  h.d_init = kDInit;

  // AB at delta = delta1/2: -K_n delta1/2 = -1500 pi.
  expect_force(concrete_normal_force(c, h, -hand.delta1 / 2), -1500 * kPi);
  EXPECT_EQ(h.state, LinkState::Elastic);
  EXPECT_EQ(h.max_closure, 0.0);

  // BC at delta = 5e-4: -(F_c1 + 3e7 (5e-4 - pi 1e-5)) = -(2700 pi + 15000).
  expect_force(concrete_normal_force(c, h, -5e-4), -(2700 * kPi + 15000));
  EXPECT_EQ(h.state, LinkState::Hardening1);
  EXPECT_TRUE(h.flags & kEverHardened);
  EXPECT_DOUBLE_EQ(h.max_closure, 5e-4);

  // delta = delta2 exactly is still BC (range delta1 < delta <= delta2): F_c2.
  expect_force(concrete_normal_force(c, h, -1e-3), -hand.fc2);
  EXPECT_EQ(h.state, LinkState::Hardening1);

  // CD at delta = 2e-3: -(F_c2 + 7.5e8 * 1e-3) = -(2700 pi + 780000).
  expect_force(concrete_normal_force(c, h, -2e-3), -(2700 * kPi + 780000));
  EXPECT_EQ(h.state, LinkState::Hardening2);
  // The same closure again stays on the envelope.
  expect_force(concrete_normal_force(c, h, -2e-3), -(2700 * kPi + 780000));
  EXPECT_EQ(h.state, LinkState::Hardening2);
}

TEST(ConcreteLaw, UnloadFromBcReloadAndPlasticClosure) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  const double f_max = 2700 * kPi + 15000;  // envelope at delta_max = 5e-4
  concrete_normal_force(c, h, -5e-4);
  // Secant 23482/5e-4 = 4.7e7 < 6e8: K_u = kappa_u K_n = 6e8.
  ASSERT_LT(f_max / 5e-4, hand.ku);
  const double plastic = 5e-4 - f_max / hand.ku;  // delta_p = 4.609e-4 m
  EXPECT_NEAR(plastic_closure(c, h), plastic, 1e-12 * 5e-4);

  // Unload to delta = 4.9e-4: F_max - 6e8 * 1e-5 = F_max - 6000.
  expect_force(concrete_normal_force(c, h, -4.9e-4), -(f_max - 6000));
  EXPECT_EQ(h.state, LinkState::Unloading);
  // At the plastic closure the force is zero.
  EXPECT_NEAR(concrete_normal_force(c, h, -plastic), 0.0, 1e-9 * f_max);
  // Reload: still on the line at 4.99e-4, F_max - 600.
  expect_force(concrete_normal_force(c, h, -4.99e-4), -(f_max - 600));
  EXPECT_EQ(h.state, LinkState::Unloading);
  // Back on BC past delta_max: delta = 6e-4, 3000 pi + 3e7 (6e-4 - pi 1e-5) = 2700 pi + 18000.
  expect_force(concrete_normal_force(c, h, -6e-4), -(2700 * kPi + 18000));
  EXPECT_EQ(h.state, LinkState::Hardening1);
  EXPECT_DOUBLE_EQ(h.max_closure, 6e-4);
}

TEST(ConcreteLaw, UnloadFromCdAndReload) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  const double f_max = 2700 * kPi + 780000;  // envelope at delta_max = 2e-3
  concrete_normal_force(c, h, -2e-3);
  // From CD the unloading line is at least as stiff as CD itself: kappa_u K_n =
  // 6e8 and the secant 3.9e8 are both below K_n/zeta2 = 7.5e8, so K_u = 7.5e8
  // (a softer line would run above the envelope).
  ASSERT_LT(hand.ku, hand.k_cd);
  const double plastic = 2e-3 - f_max / hand.k_cd;
  EXPECT_NEAR(plastic_closure(c, h), plastic, 1e-12 * 2e-3);
  expect_force(concrete_normal_force(c, h, -1.9e-3), -(f_max - 7.5e8 * 1e-4));
  EXPECT_EQ(h.state, LinkState::Unloading);
  // Reload past delta_max: CD at 2.1e-3, F_c2 + 7.5e8 * 1.1e-3.
  expect_force(concrete_normal_force(c, h, -2.1e-3), -(hand.fc2 + 7.5e8 * 1.1e-3));
  EXPECT_EQ(h.state, LinkState::Hardening2);
}

TEST(ConcreteLaw, CycleIntoCdDissipates) {
  // Loading to delta_max = 2e-3 takes the area under the envelope: AB
  // F_c1 delta1 / 2, BC F_c1 (delta2 - delta1) + K_bc (delta2 - delta1)^2 / 2, CD
  // F_c2 (delta_max - delta2) + K_cd (delta_max - delta2)^2 / 2. Unloading gives
  // back F_max^2 / (2 K_u) with K_u = K_cd; the rest, positive, is dissipated.
  // (With K_u = kappa_u K_n = 6e8 it would give back 518 J of the 437 J taken.)
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  concrete_normal_force(c, h, -2e-3);
  const double bc = hand.delta2 - hand.delta1, cd = 2e-3 - hand.delta2;
  const double taken = 0.5 * hand.fc1 * hand.delta1 + hand.fc1 * bc + 0.5 * hand.k_bc * bc * bc + hand.fc2 * cd +
                       0.5 * hand.k_cd * cd * cd;
  const double f_max = 2700 * kPi + 780000;
  const double given_back = 0.5 * f_max * f_max / hand.k_cd;
  EXPECT_NEAR(concrete_stored_energy(c, h, -2e-3), given_back, 1e-9 * given_back);
  EXPECT_GT(taken - given_back, 20.0);  // 22.4 J
  EXPECT_GT(0.5 * f_max * f_max / hand.ku, taken);
}

TEST(ConcreteLaw, SecantKeepsPlasticClosureNonNegative) {
  // kappa_u = 0.5: at delta_max = 5e-5, just past delta1 = pi 1e-5, the secant
  // (3000 pi + 3e7 (5e-5 - pi 1e-5)) / 5e-5 = 2.0e8 beats kappa_u K_n = 1.5e8,
  // so K_u is the secant and delta_p = 0.
  auto p = reference_params();
  p.unload_ratio = 0.5;
  const auto c = reference_link(p);
  LinkHistory h;
  const double f_max = 3000 * kPi + 3e7 * (5e-5 - kPi * 1e-5);
  concrete_normal_force(c, h, -5e-5);
  ASSERT_GT(f_max / 5e-5, 0.5 * 3e8);
  EXPECT_NEAR(plastic_closure(c, h), 0.0, 1e-15);
  // Half way back, half the force on the secant through the origin.
  expect_force(concrete_normal_force(c, h, -2.5e-5), -f_max / 2);
  // Tension is then measured from the first origin: AE at w = u.
  expect_force(concrete_normal_force(c, h, kPi * 0.5e-6), 3e8 * kPi * 0.5e-6);
}

TEST(ConcreteLaw, TensionFromShiftedOrigin) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  const double f_max = 2700 * kPi + 15000;
  concrete_normal_force(c, h, -5e-4);
  const double plastic = 5e-4 - f_max / hand.ku;
  // w = w_t/2 above the plastic origin: AE, K_n w = 150 pi, though u < 0.
  const double u_half_wt = -plastic + hand.wt / 2;
  ASSERT_LT(u_half_wt, 0.0);
  expect_force(concrete_normal_force(c, h, u_half_wt), 150 * kPi);
  EXPECT_EQ(h.state, LinkState::Unloading);  // hardened link, off the compression envelope
  // w = 3.5 pi 1e-6: softening, 300 pi - 6e7 (3.5 - 1) pi 1e-6 = 150 pi.
  expect_force(concrete_normal_force(c, h, -plastic + 3.5 * kPi * 1e-6), 150 * kPi);
  EXPECT_EQ(h.state, LinkState::Softening);
  EXPECT_TRUE(h.flags & kEverSoftened);
  // Pulled back to its first length (u = 0, w = delta_p = 4.6e-4 >> w_r): broken.
  EXPECT_EQ(concrete_normal_force(c, h, 0.0), 0.0);
  EXPECT_EQ(h.state, LinkState::Broken);
}

TEST(ConcreteLaw, TensionFromInitialDistance) {
  // concrete.tension_origin = "initial": the same compaction to delta_max = 5e-4
  // (delta_p = 5e-4 - F_max/K_u), then the link is slack between its plastic
  // origin and D_init, and AE starts at D_init: K_n u.
  const Hand hand;
  auto p = reference_params();
  p.tension_origin = TensionOrigin::Initial;
  const auto c = reference_link(p);
  LinkHistory h;
  const double f_max = 2700 * kPi + 15000;
  concrete_normal_force(c, h, -5e-4);
  const double plastic = 5e-4 - f_max / hand.ku;
  expect_force(concrete_normal_force(c, h, -plastic + hand.wt / 2), 0.0);  // slack: AE from delta_p would give 150 pi
  EXPECT_EQ(h.state, LinkState::Unloading);
  EXPECT_EQ(concrete_stored_energy(c, h, -plastic / 2), 0.0);
  expect_force(concrete_normal_force(c, h, hand.wt / 2), 150 * kPi);
  // Pulled back to u = 0 it does not break (from the plastic origin it would: delta_p > w_r).
  ASSERT_GT(plastic, hand.wr);
  concrete_normal_force(c, h, 0.0);
  EXPECT_NE(h.state, LinkState::Broken);
  // It breaks past w_r from D_init.
  concrete_normal_force(c, h, 1.01 * hand.wr);
  EXPECT_EQ(h.state, LinkState::Broken);
}

TEST(ConcreteContact, CompactsOnTheEnvelopeWithoutTension) {
  // A contact of two 1 cm DEs with reference distance 2 cm (concrete.contact_hardening):
  // AB up to delta1 = pi 1e-5, BC past it, the K_u line back to delta_p = delta_max - F_max/K_u,
  // no force once apart from delta_p, and no tension at all.
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  expect_force(concrete_contact_force(c, h, 2e-5), -3e8 * 2e-5);
  EXPECT_EQ(h.max_closure, 0.0);
  EXPECT_EQ(concrete_contact_force(c, h, -1e-5), 0.0);
  const double f_max = 2700 * kPi + 15000;  // BC at 5e-4, as for a link
  expect_force(concrete_contact_force(c, h, 5e-4), -f_max);
  EXPECT_EQ(h.state, LinkState::Hardening1);
  EXPECT_TRUE(h.flags & kEverHardened);
  const double plastic = 5e-4 - f_max / hand.ku;
  expect_force(concrete_contact_force(c, h, 4.9e-4), -(f_max - 6e8 * 1e-5));
  EXPECT_EQ(h.state, LinkState::Unloading);
  EXPECT_NEAR(concrete_contact_stored_energy(c, h, 4.9e-4), 0.5 * (f_max - 6000) * (f_max - 6000) / hand.ku,
              1e-9 * f_max * 1e-5);
  EXPECT_EQ(concrete_contact_force(c, h, 0.99 * plastic), 0.0);
  EXPECT_EQ(concrete_contact_force(c, h, -1e-3), 0.0);  // apart: no tension, the history stays
  EXPECT_EQ(h.max_closure, 5e-4);
  EXPECT_EQ(concrete_contact_stored_energy(c, h, 0.99 * plastic), 0.0);
}

TEST(ConcreteLaw, ElasticTensionSofteningRupture) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  expect_force(concrete_normal_force(c, h, hand.wt / 2), 150 * kPi);  // AE: K_n w_t/2
  EXPECT_EQ(h.state, LinkState::Elastic);
  expect_force(concrete_normal_force(c, h, hand.wt), 300 * kPi);      // F_tmax at w_t, still AE
  EXPECT_EQ(h.state, LinkState::Elastic);
  EXPECT_EQ(h.max_opening, 0.0);
  // Softening at 3.5 pi 1e-6 and 5.5 pi 1e-6: 300 pi - 6e7 * 2.5 pi 1e-6, - 6e7 * 4.5 pi 1e-6.
  expect_force(concrete_normal_force(c, h, 3.5 * kPi * 1e-6), 150 * kPi);
  EXPECT_EQ(h.state, LinkState::Softening);
  expect_force(concrete_normal_force(c, h, 5.5 * kPi * 1e-6), 300 * kPi - 270 * kPi);
  // w = w_r exactly: zero force, not broken yet (rupture is w > w_r).
  EXPECT_NEAR(concrete_normal_force(c, h, hand.wr), 0.0, 1e-9);
  EXPECT_EQ(h.state, LinkState::Softening);
  EXPECT_EQ(concrete_normal_force(c, h, 6.01 * kPi * 1e-6), 0.0);
  EXPECT_EQ(h.state, LinkState::Broken);
  // Broken for good: no force in tension or compression (the engine uses a contact).
  EXPECT_EQ(concrete_normal_force(c, h, 1e-6), 0.0);
  EXPECT_EQ(concrete_normal_force(c, h, -1e-4), 0.0);
  EXPECT_EQ(h.state, LinkState::Broken);
}

TEST(ConcreteLaw, SecantUnloadAndReloadInSoftening) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  const double w_max = 3.5 * kPi * 1e-6;
  const double f_at_max = 300 * kPi - 6e7 * 2.5 * kPi * 1e-6;  // 150 pi
  expect_force(concrete_normal_force(c, h, w_max), f_at_max);
  EXPECT_DOUBLE_EQ(h.max_opening, w_max);
  const double secant = f_at_max / w_max;                      // 4.29e7 N/m < K_n
  // Half way down the secant: 75 pi.
  expect_force(concrete_normal_force(c, h, w_max / 2), secant * w_max / 2);
  expect_force(concrete_normal_force(c, h, w_max / 2), 75 * kPi);
  EXPECT_EQ(h.state, LinkState::Softening);
  // Into compression: the closed crack carries K_n again (choice, docs/model-laws.md).
  expect_force(concrete_normal_force(c, h, -1e-5), -3e8 * 1e-5);
  EXPECT_EQ(h.state, LinkState::Softening);  // damaged, so not "elastic" (SPEC 3.1)
  // Reload in tension on the same secant, then back onto the softening line.
  expect_force(concrete_normal_force(c, h, 0.8 * w_max), secant * 0.8 * w_max);
  expect_force(concrete_normal_force(c, h, w_max), f_at_max);
  expect_force(concrete_normal_force(c, h, 4.5 * kPi * 1e-6), 300 * kPi - 6e7 * 3.5 * kPi * 1e-6);
  EXPECT_DOUBLE_EQ(h.max_opening, 4.5 * kPi * 1e-6);
  (void)hand;
}

TEST(ConcreteLaw, SoftenedLinkCompressedIntoHardening) {
  const Hand hand;
  const auto c = reference_link();
  LinkHistory h;
  concrete_normal_force(c, h, 3.5 * kPi * 1e-6);  // softened, w_max = 3.5 pi 1e-6
  // Compression past delta1 reaches the same envelope as a pristine link.
  expect_force(concrete_normal_force(c, h, -5e-4), -(2700 * kPi + 15000));
  EXPECT_EQ(h.state, LinkState::Hardening1);
  EXPECT_EQ(h.flags & (kEverHardened | kEverSoftened), kEverHardened | kEverSoftened);
  // Tension again: w_max is kept from the new plastic origin (secant, 150 pi at w_max).
  const double plastic = 5e-4 - (2700 * kPi + 15000) / hand.ku;
  expect_force(concrete_normal_force(c, h, -plastic + 3.5 * kPi * 1e-6), 150 * kPi);
  expect_force(concrete_normal_force(c, h, -plastic + 1.75 * kPi * 1e-6), 75 * kPi);
  EXPECT_EQ(h.state, LinkState::Softening);
}

TEST(ConcreteLaw, BrittleKeepsElasticCompressionLine) {
  const Hand hand;
  auto p = reference_params();
  p.law = ConcreteLaw::Brittle;
  const auto brittle = reference_link(p);
  const auto hardening = reference_link();
  LinkHistory hb, hh;
  for (const double closure : {5e-4, 2e-3}) {
    expect_force(concrete_normal_force(brittle, hb, -closure), -3e8 * closure);  // K_n delta
    EXPECT_EQ(hb.state, LinkState::Elastic);
  }
  // Where the hardening law bends: BC at 5e-4 is 2700 pi + 15000 = 23482 N, the brittle line 150000 N.
  expect_force(concrete_normal_force(hardening, hh, -5e-4), -(2700 * kPi + 15000));
  EXPECT_EQ(hb.max_closure, 0.0);
  EXPECT_FALSE(hb.flags & kEverHardened);
  // Unloading is on the same line, no plastic closure.
  expect_force(concrete_normal_force(brittle, hb, -1e-3), -3e8 * 1e-3);
  EXPECT_EQ(plastic_closure(brittle, hb), 0.0);
  // Same tension as the hardening law.
  expect_force(concrete_normal_force(brittle, hb, hand.wt / 2), 150 * kPi);
  expect_force(concrete_normal_force(brittle, hb, 3.5 * kPi * 1e-6), 150 * kPi);
  EXPECT_EQ(hb.state, LinkState::Softening);
  EXPECT_EQ(concrete_normal_force(brittle, hb, hand.wr * 1.01), 0.0);
  EXPECT_EQ(hb.state, LinkState::Broken);
}

TEST(ConcreteLaw, ShortBcIsClampedToAContinuousEnvelope) {
  // eps_c2 D_init = 1e-6 < delta1 = pi 1e-5: BC vanishes and CD starts at B.
  auto p = reference_params();
  p.eps_c2 = 1e-6 / 0.02;
  const auto c = reference_link(p);
  const double delta1 = kPi * 1e-5;
  EXPECT_DOUBLE_EQ(c.compaction_closure, c.yield_closure);
  LinkHistory h;
  expect_force(concrete_normal_force(c, h, -2 * delta1), -(3000 * kPi + 7.5e8 * delta1));
  EXPECT_EQ(h.state, LinkState::Hardening2);
}

// Walks the opening in steps of `step` to `target`, checking that the force
// never jumps by more than max_stiffness * |du| (continuity at every branch
// change); the step where a link breaks is the one allowed exception.
struct Walker {
  const ConcreteLinkConstants& c;
  double max_stiffness;
  LinkHistory h{};
  double u = 0.0;
  double force = 0.0;
  double worst_ratio = 0.0;
  std::set<LinkState> visited{};
  void to(double target, double step) {
    const int n = static_cast<int>(std::ceil(std::abs(target - u) / step));
    const double start = u;
    for (int k = 1; k <= n; ++k) {
      const double next = start + (target - start) * k / n;
      const LinkState before = h.state;
      const double next_force = concrete_normal_force(c, h, next);
      visited.insert(h.state);
      if (!(h.state == LinkState::Broken && before != LinkState::Broken)) {
        const double allowed = max_stiffness * std::abs(next - u);
        worst_ratio = std::max(worst_ratio, std::abs(next_force - force) / allowed);
      }
      u = next;
      force = next_force;
    }
  }
};

TEST(ConcreteLaw, ForceContinuousAcrossEveryBranchChange) {
  const Hand hand;
  const auto c = reference_link();
  // The steepest branch is CD, K_n/zeta2 = 7.5e8 N/m (> K_u = 6e8 > K_n).
  Walker walk{c, std::max({hand.kn, hand.ku, hand.k_cd})};
  const double fine = 1e-8;          // m, for the compression branches (delta1 = 3.1e-5)
  const double finer = 2e-9;         // m, for the tension branches (w_t = 3.1e-6)
  walk.to(-2e-3, fine);              // AB -> BC -> CD
  walk.to(-1.9e-3, fine);            // unloading from CD
  walk.to(-2.1e-3, fine);            // reloading back onto CD
  const double f_max = hand.fc2 + hand.k_cd * 1.1e-3;
  const double plastic = 2.1e-3 - f_max / hand.ku;
  walk.to(-plastic - 1e-6, fine);    // down the K_u line
  walk.to(-plastic + 0.6 * hand.wr, finer);  // zero force, AE, softening
  walk.to(-plastic - 1e-6, finer);   // secant back, crack closes, K_u line
  walk.to(-plastic + 0.5 * hand.wr, finer);  // secant reload (stays below w_max)
  walk.to(-plastic + 1.2 * hand.wr, finer);  // softening line, rupture
  EXPECT_LE(walk.worst_ratio, 1.0 + 1e-6);
  for (const LinkState s : {LinkState::Elastic, LinkState::Hardening1, LinkState::Hardening2,
                            LinkState::Unloading, LinkState::Softening, LinkState::Broken})
    EXPECT_TRUE(walk.visited.count(s)) << link_state_name(s);

  // BC from a link that softened first, and the pristine tension branches.
  Walker tension{c, std::max(hand.kn, hand.ku)};  // the K_u line after the BC excursion
  tension.to(0.7 * hand.wr, finer);
  tension.to(-2 * hand.delta1, fine);
  tension.to(0.8 * hand.wr, finer);
  EXPECT_LE(tension.worst_ratio, 1.0 + 1e-6);
}

// Trapezoid work sum W = sum (F_k + F_k+1)/2 (u_k+1 - u_k) along a path, with
// the stored energy at each point (all in J).
struct EnergyWalker {
  const ConcreteLinkConstants& c;
  LinkHistory h{};
  double u = 0.0;
  double force = 0.0;
  double work = 0.0;
  double worst_elastic_gap = 0.0;  // max |W - E| (J), meaningful for elastic paths only
  void to(double target, int steps) {
    const double start = u;
    for (int k = 1; k <= steps; ++k) {
      const double next = start + (target - start) * k / steps;
      const double next_force = concrete_normal_force(c, h, next);
      work += 0.5 * (force + next_force) * (next - u);
      u = next;
      force = next_force;
      worst_elastic_gap = std::max(worst_elastic_gap, std::abs(work - stored()));
    }
  }
  double stored() const { return concrete_stored_energy(c, h, u); }
};

TEST(ConcreteLaw, ElasticCycleStoresAllTheWork) {
  const Hand hand;
  const auto c = reference_link();
  EnergyWalker walk{c};
  walk.to(-0.9 * hand.delta1, 1000);
  // Stored at 0.9 delta1: K_n (0.9 delta1)^2 / 2.
  EXPECT_NEAR(walk.stored(), 0.5 * hand.kn * std::pow(0.9 * hand.delta1, 2), 1e-12);
  walk.to(0.0, 1000);
  walk.to(0.9 * hand.wt, 1000);
  EXPECT_NEAR(walk.stored(), 0.5 * hand.kn * std::pow(0.9 * hand.wt, 2), 1e-14);
  walk.to(0.0, 1000);
  EXPECT_EQ(walk.h.state, LinkState::Elastic);
  const double scale = 0.5 * hand.kn * hand.delta1 * hand.delta1;  // 0.15 J
  EXPECT_LE(walk.worst_elastic_gap, 1e-9 * scale);
  EXPECT_NEAR(walk.work, 0.0, 1e-9 * scale);
  EXPECT_NEAR(walk.stored(), 0.0, 1e-9 * scale);
}

TEST(ConcreteLaw, HardeningCycleDissipatesTheEnclosedArea) {
  const Hand hand;
  const auto c = reference_link();
  const double delta_max = 5e-4;
  const double f_max = hand.fc1 + hand.k_bc * (delta_max - hand.delta1);  // 2700 pi + 15000
  const double plastic = delta_max - f_max / hand.ku;
  // Area under AB + BC up to delta_max, minus the triangle given back along K_u.
  const double loading_area = 0.5 * hand.kn * hand.delta1 * hand.delta1 +
                              hand.fc1 * (delta_max - hand.delta1) +
                              0.5 * hand.k_bc * std::pow(delta_max - hand.delta1, 2);
  const double returned = 0.5 * f_max * (delta_max - plastic);  // = F_max^2/(2 K_u)
  const double dissipated = loading_area - returned;

  EnergyWalker walk{c};
  walk.to(-hand.delta1, 1000);  // a waypoint at B keeps the trapezoid sum exact
  EXPECT_NEAR(walk.work - walk.stored(), 0.0, 1e-9 * dissipated);
  walk.to(-delta_max, 20000);
  EXPECT_NEAR(walk.stored(), f_max * f_max / (2 * hand.ku), 1e-9 * returned);
  EXPECT_NEAR(walk.work, loading_area, 1e-9 * loading_area);
  // Unloading: the dissipation stays constant, the stored energy goes to 0 at delta_p.
  walk.to(-0.5 * (delta_max + plastic), 1000);
  EXPECT_NEAR(walk.work - walk.stored(), dissipated, 1e-9 * dissipated);
  walk.to(-plastic, 1000);
  EXPECT_NEAR(walk.stored(), 0.0, 1e-9 * dissipated);
  EXPECT_GT(walk.work - walk.stored(), 0.0);
  EXPECT_NEAR(walk.work - walk.stored(), dissipated, 1e-9 * dissipated);
}

TEST(ConcreteLaw, SofteningCycleDissipatesTheEnclosedArea) {
  const Hand hand;
  const auto c = reference_link();
  const double w_max = 3.5 * kPi * 1e-6;
  const double f_at_max = hand.ftmax - hand.k_soft * (w_max - hand.wt);  // 150 pi
  // Area under AE and the softening line, minus the secant triangle.
  const double loading_area = 0.5 * hand.ftmax * hand.wt + 0.5 * (hand.ftmax + f_at_max) * (w_max - hand.wt);
  const double dissipated = loading_area - 0.5 * f_at_max * w_max;
  EnergyWalker walk{c};
  walk.to(hand.wt, 1000);
  walk.to(w_max, 1000);
  EXPECT_NEAR(walk.stored(), 0.5 * f_at_max * w_max, 1e-9 * loading_area);
  walk.to(0.0, 1000);
  EXPECT_NEAR(walk.work, dissipated, 1e-9 * loading_area);
  EXPECT_NEAR(walk.stored(), 0.0, 1e-12);
}

TEST(ConcreteShear, ElasticThenSlidingUnderCompressionWithoutBreaking) {
  const Hand hand;
  auto p = reference_params();
  p.shear_breaks_link = false;
  const auto c = reference_link(p);
  const double normal = -1e4;  // N, compression
  const double limit = hand.cohesion + 1e4 * hand.tan_phi;  // 400 pi + 1e4/sqrt(3) = 7030 N
  Vec3 shear = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
  const Vec3 step(1e-4, 0.0, 0.0);
  auto out = concrete_shear_moment(c, normal, shear, moment, step, Vec3::Zero());
  expect_force(shear.x(), -6e7 * 1e-4);  // -K_s du = -6000 N, below the limit
  EXPECT_FALSE(out.slid);
  EXPECT_EQ(out.sliding_dissipated, 0.0);
  out = concrete_shear_moment(c, normal, shear, moment, step, Vec3::Zero());
  EXPECT_TRUE(out.slid);
  EXPECT_FALSE(out.cohesion_lost);
  expect_force(shear.x(), -limit);  // trial -12000 scaled back
  expect_force(shear.norm(), limit);
  expect_force(out.sliding_dissipated * 1e6, limit * (12000 - limit) / 6e7 * 1e6);
}

TEST(ConcreteShear, SlidingUnderTension) {
  const Hand hand;
  auto p = reference_params();
  p.shear_breaks_link = false;
  const auto c = reference_link(p);
  Vec3 shear = Vec3::Zero(), moment = Vec3::Zero();
  // F = +500 N: the limit drops to 400 pi - 500/sqrt(3) = 968 N; trial 6e7 * 2e-5 = 1200 N.
  const double limit = hand.cohesion - 500 * hand.tan_phi;
  auto out = concrete_shear_moment(c, 500.0, shear, moment, Vec3(0.0, 2e-5, 0.0), Vec3::Zero());
  EXPECT_TRUE(out.slid);
  expect_force(shear.y(), -limit);
  // F = 3000 N > C S_int / tan(phi) = 2177 N: no shear strength left at all.
  shear = Vec3(0.0, 10.0, 0.0);
  out = concrete_shear_moment(c, 3000.0, shear, moment, Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(out.slid);
  EXPECT_EQ(shear.norm(), 0.0);
}

TEST(ConcreteShear, SlidingLosesCohesionThenFrictionLimit) {
  const Hand hand;
  const auto c = reference_link();  // shear_breaks_link = true (SPEC 3.2 default)
  Vec3 shear = Vec3::Zero(), moment = Vec3::Zero();
  // Trial 2e-4 * 6e7 = 12000 N at F = -1e4 N exceeds 7030 N: cohesion lost,
  // shear left at its trial value for the caller.
  auto out = concrete_shear_moment(c, -1e4, shear, moment, Vec3(1e-4, 1e-4 * std::sqrt(3.0), 0.0),
                                   Vec3::Zero());
  EXPECT_TRUE(out.slid);
  EXPECT_TRUE(out.cohesion_lost);
  EXPECT_EQ(out.sliding_dissipated, 0.0);
  expect_force(shear.norm(), 12000);
  // The contact it becomes: F_contact = -1e4 N, |F_s| <= 1e4 tan 30 = 5774 N, same direction.
  const double limit = friction_limit(-1e4, c.tan_friction);
  expect_force(limit, 1e4 * hand.tan_phi);
  const double dissipated = scale_to_limit(shear, limit, c.shear_stiffness);
  expect_force(shear.norm(), 1e4 * hand.tan_phi);
  expect_force(shear.x() / shear.y() * 1e6, 1e6 / std::sqrt(3.0));
  expect_force(dissipated * 1e6, limit * (12000 - limit) / 6e7 * 1e6);
  // A separated contact carries no shear.
  EXPECT_EQ(friction_limit(0.0, c.tan_friction), 0.0);
  EXPECT_EQ(friction_limit(+100.0, c.tan_friction), 0.0);
}

TEST(ConcreteShear, MomentLimit) {
  const Hand hand;
  const auto c = reference_link();
  Vec3 shear = Vec3::Zero(), moment = Vec3::Zero();
  // |M| <= eta |F| R_avg = 0.1 * 1e4 * 0.01 = 10 N m; k_r = 6e3 N m/rad.
  const Vec3 turn(0.0, 0.0, 1e-3);
  auto out = concrete_shear_moment(c, -1e4, shear, moment, Vec3::Zero(), turn);
  expect_force(moment.z(), -hand.kr * 1e-3);  // -6 N m
  EXPECT_EQ(out.moment_dissipated, 0.0);
  out = concrete_shear_moment(c, -1e4, shear, moment, Vec3::Zero(), turn);
  expect_force(moment.z(), -10.0);            // trial -12 scaled back
  expect_force(out.moment_dissipated * 1e6, 10.0 * (12.0 - 10.0) / 6e3 * 1e6);
  // The limit uses |F|: the same in tension; no normal force, no moment.
  moment = Vec3(0.0, 0.0, 50.0);
  concrete_shear_moment(c, +1e4, shear, moment, Vec3::Zero(), Vec3::Zero());
  expect_force(moment.z(), 10.0);
  concrete_shear_moment(c, 0.0, shear, moment, Vec3::Zero(), Vec3::Zero());
  EXPECT_EQ(moment.norm(), 0.0);
}

TEST(ConcreteShear, StoredEnergy) {
  // |F_s|^2/(2 K_s) + |M|^2/(2 k_r) = 6000^2/1.2e8 + 6^2/1.2e4 = 0.3 + 0.003 J.
  EXPECT_NEAR(shear_moment_stored_energy(Vec3(0, -6000, 0), Vec3(0, 0, 6), 6e7, 6e3), 0.303, 1e-12);
}

TEST(LinkHistory, PerLinkStateSize) {
  // docs/model-laws.md: 28 bytes of kind and history (3 doubles, 3 bytes, 4-byte
  // alignment) + 2 x 24 bytes (shear, moment) + 2 x 4 bytes of indices.
  EXPECT_EQ(sizeof(LinkHistory), 28u);
  EXPECT_EQ(sizeof(LinkHistory) + 2 * sizeof(Vec3) + 2 * sizeof(Index), 84u);
}

}  // namespace
}  // namespace demcrete
