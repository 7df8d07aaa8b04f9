// One interaction, two ways: the single-link driver (laws/link_driver.hpp, what
// `demcrete law` runs) against a two-DE engine run, on the same prescribed
// history: closing into hardening, unloading, opening to rupture, re-contact
// into the contact's own compaction. Both call interaction_step
// (laws/interaction_step.hpp) or, in the engine, the vectorised kernel lanes
// held to it; fed the same centre distances, they give the same normal forces,
// to the bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "laws/link_driver.hpp"
#include "test_helpers.hpp"

namespace demcrete {
namespace {

// A phase of the history: the opening u = D - D_init to reach, in `steps` steps
// of constant velocity.
struct Phase {
  double opening;
  int steps;
};

class DriverAgainstEngine : public ::testing::TestWithParam<double> {};

TEST_P(DriverAgainstEngine, SameNormalForcesAtEveryStep) {
  const double r = 0.01;
  const double d_init = GetParam() * 2.0 * r;  // touching, or linked with an initial overlap
  Simulation sim = test::empty_simulation();
  sim.params.simulation.cohesive = true;
  // DE 0 fixed at the origin; DE 1 fully fixed too, so that it follows the
  // prescribed velocity exactly (x += v dt): its motion is the history.
  sim.particles.add(Vec3::Zero(), r, 2400, Material::Concrete, true);
  sim.particles.add(Vec3(d_init, 0, 0), r, 2400, Material::Concrete, true);
  sim.initialise();
  ASSERT_EQ(sim.interactions.size(), 1u);
  ASSERT_EQ(sim.interactions.history[0].kind, InteractionKind::ConcreteLink);
  ASSERT_EQ(sim.interactions.history[0].d_init, d_init);

  LinkDriver driver(sim.params.concrete, sim.params.steel, r, r, d_init, false);

  // The history in units of the link's delta1, w_r and delta_p, worked out from
  // SPEC 3.1: past delta1 into BC, back, open past w_r from the plastic origin,
  // then close again past the contact's own delta1 (the broken link touches at
  // min(R_i + R_j, D_init - delta_p)).
  const ConcreteLinkConstants c = concrete_link_constants(r, r, d_init, sim.params.concrete);
  const double delta1 = c.yield_closure;
  LinkHistory hardened;
  hardened.max_closure = 3.0 * delta1;
  const double delta_p = plastic_closure(c, hardened);
  ASSERT_GT(delta_p, 0.0);
  const double touch = std::min(2.0 * r, d_init - delta_p);
  const std::vector<Phase> history = {
      {-3.0 * delta1, 60},                              // AB, then BC (hardening1)
      {-0.5 * (3.0 * delta1 + delta_p), 30},            // down the K_u line (unloading)
      {2.0 * c.rupture_opening, 80},                    // AE from the plastic origin, softening, rupture
      {3.0 * c.rupture_opening, 10},                    // apart
      {touch - d_init - 2.5 * delta1, 90},              // re-contact: AB of the contact, then its BC
      {touch - d_init - 1.0 * delta1, 20},              // the contact's unloading line
  };

  double x = d_init;  // DE 1's position, as the engine's integration moves it
  bool hardening = false, broke = false, recontact = false, contact_hardening = false;
  int step = 0;
  auto bits = [](double a) { return std::bit_cast<std::uint64_t>(a + 0.0); };  // -0 and +0 alike
  for (const Phase& phase : history) {
    const double velocity = (d_init + phase.opening - x) / (phase.steps * sim.dt);
    for (int s = 0; s < phase.steps; ++s, ++step) {
      sim.particles.velocity[1] = Vec3(velocity, 0, 0);
      // The distance the engine's step sees: |x_1 - x_0| = x, exactly (y = z = 0).
      ASSERT_EQ(sim.particles.position[1].x(), x) << "step " << step;
      sim.step();
      const LinkDriver::Row row = driver.step_to(x, 0.0, 0.0);
      const double engine_force = sim.interactions.normal_force[0];
      ASSERT_EQ(bits(engine_force), bits(row.normal_force))
          << "step " << step << ": engine " << engine_force << ", driver " << row.normal_force << ", state "
          << link_state_name(row.state);
      ASSERT_EQ(reported_state(sim.interactions.history[0]), row.state) << "step " << step;
      const LinkHistory& h = driver.history();
      hardening |= h.kind == InteractionKind::ConcreteLink && h.state == LinkState::Hardening1;
      broke |= row.state == LinkState::Broken;
      recontact |= broke && row.normal_force < 0.0;
      contact_hardening |= broke && h.state == LinkState::Hardening1;
      x += velocity * sim.dt;
    }
  }
  // The history went through every branch it was meant to.
  EXPECT_TRUE(hardening);
  EXPECT_TRUE(broke);
  EXPECT_TRUE(recontact);
  EXPECT_TRUE(contact_hardening);
  // It touched where the link carried no force (delta_max reached to round-off).
  EXPECT_NEAR(driver.history().d_init, touch, 1e-9 * d_init);
}

INSTANTIATE_TEST_SUITE_P(TouchingAndOverlapping, DriverAgainstEngine, ::testing::Values(1.0, 0.975));

}  // namespace
}  // namespace demcrete
