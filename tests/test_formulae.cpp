// Empirical formulae (SPEC 8): check values from the SPEC, cases worked out by
// hand from the formulas, the Li & Chen branch switch, the Fullard scaling laws
// and input validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "analysis/formulae.hpp"
#include "core/error.hpp"

namespace demcrete {
namespace {

constexpr double pi = std::numbers::pi;

LiChenInput li_chen_case(double mass_kg, double velocity_m_s, double diameter_m) {
  LiChenInput in;
  in.mass_kg = mass_kg;
  in.velocity_m_s = velocity_m_s;
  in.diameter_m = diameter_m;
  return in;
}

FullardInput fullard_case(double mass_kg, double diameter_m, double thickness_m) {
  FullardInput in;
  in.mass_kg = mass_kg;
  in.diameter_m = diameter_m;
  in.thickness_m = thickness_m;
  return in;
}

// ---- SPEC 8 check values: rho_c 2400, f_c 40 MPa, d 0.2 m, H0 0.8 m, r 0, flat.

TEST(Fullard, SpecCheckValue) {
  EXPECT_NEAR(fullard_ballistic_limit_m_s(fullard_case(317.0, 0.2, 0.8)), 90.0, 0.1);
  EXPECT_NEAR(fullard_mass_at_ballistic_limit_kg(fullard_case(0.0, 0.2, 0.8), 90.0), 317.0, 0.5);
}

TEST(LiChen, SpecCheckValues) {
  const LiChenResult light = li_chen_penetration(li_chen_case(100.0, 90.0, 0.2));
  EXPECT_NEAR(light.x_over_d, 0.46, 0.005);
  EXPECT_EQ(light.branch, "shallow");
  EXPECT_NEAR(light.x_m, 0.46 * 0.2, 0.001);
  const LiChenResult heavy = li_chen_penetration(li_chen_case(310.0, 90.0, 0.2));
  EXPECT_NEAR(heavy.x_over_d, 0.79, 0.005);
  EXPECT_EQ(heavy.branch, "deep");  // 0.79 > k = 0.707
}

// ---- Li & Chen worked by hand. f_c = 100 MPa makes S = 72 / sqrt(100) = 7.2;
// d = 0.1 m, d^3 = 1e-3 m^3; S d^3 f_c = 7.2 * 1e-3 * 1e8 = 7.2e5 J;
// M = 20 kg, rho_c = 2500: rho_c d^3 = 2.5 kg, so N = 8 / N*.

LiChenInput clean_case(double velocity_m_s, NoseShape nose) {
  LiChenInput in = li_chen_case(20.0, velocity_m_s, 0.1);
  in.fc_pa = 100e6;
  in.density_kg_m3 = 2500.0;
  in.nose = nose;
  return in;
}

TEST(LiChen, FlatShallowByHand) {
  // V = 120: I = 20 * 14400 / 7.2e5 = 0.4 < pi k / 4 = 0.555, so shallow.
  const LiChenResult r = li_chen_penetration(clean_case(120.0, NoseShape::Flat));
  EXPECT_NEAR(r.S, 7.2, 1e-12);
  EXPECT_DOUBLE_EQ(r.N_star, 1.0);
  EXPECT_NEAR(r.impact_function_I, 0.4, 1e-12);
  EXPECT_NEAR(r.geometry_function_N, 8.0, 1e-12);
  EXPECT_NEAR(r.k, 0.707, 1e-15);
  // kpi/(4N) = 0.707 pi / 32 = 0.069410; I/N = 0.05;
  // x/d = sqrt(4 * 0.707 / pi * 0.4 * 1.069410 / 1.05) = sqrt(0.366728) = 0.60558
  const double x_over_d =
      std::sqrt(4.0 * 0.707 / pi * 0.4 * (1.0 + 0.707 * pi / 32.0) / (1.0 + 0.4 / 8.0));
  EXPECT_NEAR(x_over_d, 0.60558, 1e-5);
  EXPECT_NEAR(r.x_over_d, x_over_d, 1e-12);
  EXPECT_EQ(r.branch, "shallow");
  EXPECT_NEAR(r.x_m, 0.1 * x_over_d, 1e-13);
}

TEST(LiChen, FlatDeepByHand) {
  // V = 300: I = 20 * 90000 / 7.2e5 = 2.5 > 0.555, so deep.
  const LiChenResult r = li_chen_penetration(clean_case(300.0, NoseShape::Flat));
  EXPECT_NEAR(r.impact_function_I, 2.5, 1e-12);
  // x/d = (2/pi) * 8 * ln(1.3125 / 1.069410) + 0.707 = 5.092958 * 0.204827 + 0.707 = 1.75018
  const double x_over_d =
      2.0 / pi * 8.0 * std::log((1.0 + 2.5 / 8.0) / (1.0 + 0.707 * pi / 32.0)) + 0.707;
  EXPECT_NEAR(x_over_d, 1.75018, 1e-5);
  EXPECT_NEAR(r.x_over_d, x_over_d, 1e-12);
  EXPECT_EQ(r.branch, "deep");
}

TEST(LiChen, HemisphericalByHand) {
  // N* = 1/2: N = 16; h = d/2: k = 0.707 + 0.5 = 1.207. I = 0.4 < pi 1.207 / 4: shallow.
  const LiChenResult r = li_chen_penetration(clean_case(120.0, NoseShape::Hemispherical));
  EXPECT_DOUBLE_EQ(r.N_star, 0.5);
  EXPECT_NEAR(r.geometry_function_N, 16.0, 1e-12);
  EXPECT_NEAR(r.k, 1.207, 1e-12);
  // x/d = sqrt(4 * 1.207 / pi * 0.4 * (1 + 1.207 pi / 64) / (1 + 0.4/16)) = 0.79703
  const double x_over_d =
      std::sqrt(4.0 * 1.207 / pi * 0.4 * (1.0 + 1.207 * pi / 64.0) / (1.0 + 0.4 / 16.0));
  EXPECT_NEAR(x_over_d, 0.79703, 1e-5);
  EXPECT_NEAR(r.x_over_d, x_over_d, 1e-12);
  EXPECT_EQ(r.branch, "shallow");
}

TEST(LiChen, OgiveByHand) {
  // psi = 2.5: N* = 1/7.5 - 1/150 = 19/150, N = 8 * 150 / 19 = 63.158;
  // h = d sqrt(2.5 - 0.25) = 1.5 d: k = 2.207. I = 2.5 > pi 2.207 / 4 = 1.733: deep.
  LiChenInput in = clean_case(300.0, NoseShape::Ogive);
  in.crh = 2.5;
  const LiChenResult r = li_chen_penetration(in);
  EXPECT_NEAR(r.N_star, 19.0 / 150.0, 1e-15);
  EXPECT_NEAR(r.geometry_function_N, 8.0 * 150.0 / 19.0, 1e-10);
  EXPECT_NEAR(r.k, 2.207, 1e-12);
  const double N = 8.0 * 150.0 / 19.0;
  // x/d = (2/pi) N ln((1 + 2.5/N) / (1 + 2.207 pi / (4N))) + 2.207 = 2.67923
  const double x_over_d =
      2.0 / pi * N * std::log((1.0 + 2.5 / N) / (1.0 + 2.207 * pi / (4.0 * N))) + 2.207;
  EXPECT_NEAR(x_over_d, 2.67923, 1e-5);
  EXPECT_NEAR(r.x_over_d, x_over_d, 1e-12);
  EXPECT_EQ(r.branch, "deep");
}

TEST(LiChen, NoseLengthOverride) {
  // A flat nose with h = 0.05 m given explicitly: k = 0.707 + 0.05 / 0.1 = 1.207,
  // N* stays 1 (flat): N = 8.
  LiChenInput in = clean_case(120.0, NoseShape::Flat);
  in.nose_length_m = 0.05;
  const LiChenResult r = li_chen_penetration(in);
  EXPECT_NEAR(r.k, 1.207, 1e-12);
  EXPECT_NEAR(r.geometry_function_N, 8.0, 1e-12);
  const double x_over_d =
      std::sqrt(4.0 * 1.207 / pi * 0.4 * (1.0 + 1.207 * pi / 32.0) / (1.0 + 0.4 / 8.0));
  EXPECT_NEAR(r.x_over_d, x_over_d, 1e-12);
}

TEST(LiChen, NosePieces) {
  EXPECT_DOUBLE_EQ(li_chen_nose_length_m(NoseShape::Flat, 0.2, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(li_chen_nose_length_m(NoseShape::Hemispherical, 0.2, 3.0), 0.1);
  // A CRH 0.5 ogive is a hemisphere: same h and N*.
  EXPECT_NEAR(li_chen_nose_length_m(NoseShape::Ogive, 0.2, 0.5), 0.1, 1e-15);
  EXPECT_NEAR(li_chen_nose_factor_N_star(NoseShape::Ogive, 0.5), 0.5, 1e-15);
  // psi = 3: 1/9 - 1/216 = 23/216; h = d sqrt(2.75).
  EXPECT_NEAR(li_chen_nose_factor_N_star(NoseShape::Ogive, 3.0), 23.0 / 216.0, 1e-15);
  EXPECT_NEAR(li_chen_nose_length_m(NoseShape::Ogive, 0.2, 3.0), 0.2 * std::sqrt(2.75), 1e-15);
  // S = 72 / sqrt(40) = 11.3842
  EXPECT_NEAR(li_chen_strength_factor_S(40e6), 11.3842, 1e-4);
}

// ---- The branch switch: at I = pi k / 4 the shallow formula gives
// sqrt((4k/pi)(pi k/4)(1 + kpi/4N)/(1 + kpi/4N)) = k and the deep one
// (2/pi) N ln(1) + k = k, so x/d is continuous at x/d = k.

TEST(LiChen, BothBranchesGiveKAtTheSwitch) {
  for (double k : {0.707, 1.207, 2.207}) {
    for (double N : {0.5, 5.0, 60.0}) {
      const double switch_I = pi * k / 4.0;
      EXPECT_NEAR(li_chen_shallow_x_over_d(switch_I, N, k), k, 1e-12) << k << " " << N;
      EXPECT_NEAR(li_chen_deep_x_over_d(switch_I, N, k), k, 1e-12) << k << " " << N;
    }
  }
}

TEST(LiChen, BranchSwitchIsContinuous) {
  // Flat, d = 0.2, M = 100: the velocity where I = pi k / 4.
  const double S = 72.0 / std::sqrt(40.0);
  const double k = 0.707;
  const double switch_v = std::sqrt(pi * k / 4.0 * S * 0.008 * 40e6 / 100.0);
  const LiChenResult at = li_chen_penetration(li_chen_case(100.0, switch_v, 0.2));
  EXPECT_NEAR(at.impact_function_I, pi * k / 4.0, 1e-12);
  EXPECT_NEAR(at.x_over_d, k, 1e-12);
  const LiChenResult below = li_chen_penetration(li_chen_case(100.0, switch_v * (1 - 1e-6), 0.2));
  const LiChenResult above = li_chen_penetration(li_chen_case(100.0, switch_v * (1 + 1e-6), 0.2));
  EXPECT_EQ(below.branch, "shallow");
  EXPECT_EQ(above.branch, "deep");
  EXPECT_LT(below.x_over_d, k);
  EXPECT_GT(above.x_over_d, k);
  EXPECT_NEAR(above.x_over_d - below.x_over_d, 0.0, 1e-5);
}

// The seed's Eq. 13 as printed, on the clean flat case of FlatShallowByHand (I = 0.4,
// N = 8, k = 0.707): the inner term is 1.069410 / 1.05 * 0.900183 * 0.4 = 0.366728
// (the square of the SPEC's shallow x/d), and 1.628 * 0.366728^1.395 = 1.628 * 0.246752
// = 0.401712.
TEST(LiChen, SeedEquation13AsPrintedByHand) {
  const LiChenResult r = li_chen_penetration(clean_case(120.0, NoseShape::Flat));
  const double inner = 4.0 * 0.707 / pi * 0.4 * (1.0 + 0.707 * pi / 32.0) / (1.0 + 0.4 / 8.0);
  EXPECT_NEAR(inner, 0.366728, 1e-6);
  EXPECT_NEAR(std::pow(inner, 1.395), 0.246752, 1e-6);
  EXPECT_NEAR(r.seed_eq13_x_over_d, 0.401712, 1e-6);
  EXPECT_NEAR(r.seed_eq13_x_m, 0.1 * r.seed_eq13_x_over_d, 1e-13);
  // At the SPEC 8 check case of 100 kg (x/d = 0.46 by SPEC 8), Eq. 13 gives 0.188.
  EXPECT_NEAR(li_chen_penetration(li_chen_case(100.0, 90.0, 0.2)).seed_eq13_x_over_d, 0.1876, 0.0005);
}

TEST(LiChen, DepthGrowsWithVelocity) {
  double previous = 0.0;
  for (double v = 20.0; v <= 600.0; v += 20.0) {
    const double x = li_chen_penetration(li_chen_case(100.0, v, 0.2)).x_over_d;
    EXPECT_GT(x, previous) << v;
    previous = x;
  }
}

// ---- Fullard worked by hand: rho_c = 4096 = 4^6, f_c = 36e6 = 6000^2,
// r = 0.06 (r + 0.3 = 0.6^2), d H0^2 / M = 0.25 * 1 / 2 = 0.125 = 0.25^(3/2):
// V_p = 1.3 * 4 * 6000 * 0.25 * 0.6 = 4680 m/s.

TEST(Fullard, ByHand) {
  FullardInput in = fullard_case(2.0, 0.25, 1.0);
  in.density_kg_m3 = 4096.0;
  in.fc_pa = 36e6;
  in.reinforcement_pct = 0.06;
  EXPECT_NEAR(fullard_ballistic_limit_m_s(in), 4680.0, 1e-9);
  EXPECT_NEAR(fullard_mass_at_ballistic_limit_kg(in, 4680.0), 2.0, 1e-12);
  // Mass that makes V_p = 4680 / 4: M^(2/3) four times larger, M = 2 * 8 = 16.
  EXPECT_NEAR(fullard_mass_at_ballistic_limit_kg(in, 1170.0), 16.0, 1e-11);
}

TEST(Fullard, ScalingLaws) {
  const FullardInput base = fullard_case(317.0, 0.2, 0.8);
  const double v0 = fullard_ballistic_limit_m_s(base);
  // V_p ~ M^(-2/3): eight times the mass, a quarter of the velocity.
  FullardInput heavier = base;
  heavier.mass_kg *= 8.0;
  EXPECT_NEAR(fullard_ballistic_limit_m_s(heavier), v0 / 4.0, 1e-12 * v0);
  heavier.mass_kg = 100.0;
  EXPECT_NEAR(fullard_ballistic_limit_m_s(heavier), v0 * std::pow(100.0 / 317.0, -2.0 / 3.0),
              1e-12 * v0);
  // V_p ~ sqrt(r + 0.3): r = 0.9 doubles it (sqrt(1.2 / 0.3) = 2).
  FullardInput reinforced = base;
  reinforced.reinforcement_pct = 0.9;
  EXPECT_NEAR(fullard_ballistic_limit_m_s(reinforced), 2.0 * v0, 1e-12 * v0);
  // V_p ~ H0^(4/3) and d^(2/3): doubling H0 and halving d gives 2^(4/3 - 2/3) = 2^(2/3).
  FullardInput thicker = base;
  thicker.thickness_m *= 2.0;
  thicker.diameter_m /= 2.0;
  EXPECT_NEAR(fullard_ballistic_limit_m_s(thicker), v0 * std::cbrt(4.0), 1e-12 * v0);
  // V_p ~ f_c^(1/2) rho_c^(1/6): 4 f_c and 64 rho_c give 2 * 2 = 4 (a light
  // concrete, so that 64 times its density stays within the density bound).
  FullardInput light = base;
  light.density_kg_m3 = 1000.0;
  const double v_light = fullard_ballistic_limit_m_s(light);
  FullardInput stronger = light;
  stronger.fc_pa *= 4.0;
  stronger.density_kg_m3 *= 64.0;
  EXPECT_NEAR(fullard_ballistic_limit_m_s(stronger), 4.0 * v_light, 1e-12 * v_light);
}

TEST(Fullard, InverseRoundTrip) {
  FullardInput in = fullard_case(0.0, 0.3, 1.2);
  in.reinforcement_pct = 0.5;
  for (double v : {30.0, 90.0, 250.0}) {
    in.mass_kg = fullard_mass_at_ballistic_limit_kg(in, v);
    EXPECT_NEAR(fullard_ballistic_limit_m_s(in), v, 1e-10 * v);
  }
}

// ---- Input validation: InputError naming the option, line 0.

template <class F>
void expect_input_error(F&& call, const std::string& option) {
  try {
    call();
    ADD_FAILURE() << "no InputError for " << option;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), option);
    EXPECT_EQ(e.line(), 0);
    EXPECT_FALSE(std::string(e.what()).empty());
  }
}

TEST(LiChen, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto with = [](auto change) {
    LiChenInput in = li_chen_case(100.0, 90.0, 0.2);
    change(in);
    return [in] { li_chen_penetration(in); };
  };
  expect_input_error(with([](LiChenInput& in) { in.mass_kg = 0.0; }), "--mass_kg");
  expect_input_error(with([&](LiChenInput& in) { in.mass_kg = nan; }), "--mass_kg");
  expect_input_error(with([](LiChenInput& in) { in.velocity_m_s = -90.0; }), "--velocity_m_s");
  expect_input_error(with([](LiChenInput& in) { in.diameter_m = 0.0; }), "--diameter_m");
  expect_input_error(with([&](LiChenInput& in) { in.diameter_m = inf; }), "--diameter_m");
  expect_input_error(with([](LiChenInput& in) { in.fc_pa = -1.0; }), "--fc_pa");
  expect_input_error(with([](LiChenInput& in) { in.density_kg_m3 = 0.0; }), "--density_kg_m3");
  expect_input_error(with([](LiChenInput& in) { in.nose_length_m = -0.01; }), "--nose_length_m");
  expect_input_error(with([](LiChenInput& in) {
                       in.nose = NoseShape::Ogive;
                       in.crh = 0.4;
                     }),
                     "--crh");
  // The CRH only matters for an ogive.
  LiChenInput flat = li_chen_case(100.0, 90.0, 0.2);
  flat.crh = 0.0;
  EXPECT_NO_THROW(li_chen_penetration(flat));
  try {
    li_chen_penetration(li_chen_case(-1.0, 90.0, 0.2));
    ADD_FAILURE() << "no InputError for a negative mass";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 1e+06]"), std::string::npos) << e.what();
  }
}

TEST(Fullard, RejectsBadInput) {
  auto with = [](auto change) {
    FullardInput in = fullard_case(317.0, 0.2, 0.8);
    change(in);
    return [in] { fullard_ballistic_limit_m_s(in); };
  };
  expect_input_error(with([](FullardInput& in) { in.mass_kg = -3.0; }), "--mass_kg");
  expect_input_error(with([](FullardInput& in) { in.diameter_m = 0.0; }), "--diameter_m");
  expect_input_error(with([](FullardInput& in) { in.thickness_m = 0.0; }), "--thickness_m");
  expect_input_error(with([](FullardInput& in) { in.fc_pa = 0.0; }), "--fc_pa");
  expect_input_error(with([](FullardInput& in) { in.density_kg_m3 = -2400.0; }),
                     "--density_kg_m3");
  expect_input_error(with([](FullardInput& in) { in.reinforcement_pct = -0.1; }),
                     "--reinforcement_pct");
  const FullardInput target = fullard_case(0.0, 0.2, 0.8);  // mass unused by the inverse
  EXPECT_NO_THROW(fullard_mass_at_ballistic_limit_kg(target, 90.0));
  expect_input_error([&] { fullard_mass_at_ballistic_limit_kg(target, 0.0); }, "--velocity_m_s");
  FullardInput thin = target;
  thin.thickness_m = -1.0;
  expect_input_error([&] { fullard_mass_at_ballistic_limit_kg(thin, 90.0); }, "--thickness_m");
}

}  // namespace
}  // namespace demcrete
