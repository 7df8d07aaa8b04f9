// The rigid missile body: its analytic surface and its contacts with DEs (SPEC 1, 3.7).
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"

namespace demcrete {
namespace {

RigidBody flat_missile(double mass, double diameter) {
  MissileParams p;
  p.mass_kg = mass;
  p.diameter_m = diameter;
  return make_missile(p);
}

// L follows from M and the steel density (SPEC 1); the nose face is L/2 ahead
// of the centre of mass; distances to the faces, the side and the rim are exact.
TEST(RigidBody, FlatMissileGeometry) {
  const RigidBody b = flat_missile(34.5, 0.278);
  const double a = 0.139, length = 34.5 / (7850.0 * kPi * a * a);
  EXPECT_NEAR(b.nose_base_z - b.tail_z, length, 1e-12);
  EXPECT_NEAR(b.nose_base_z, 0.5 * length, 1e-12);
  EXPECT_NEAR(b.inertia_body.z(), 0.5 * 34.5 * a * a, 1e-12);
  Vec3 n;
  EXPECT_NEAR(b.signed_distance(Vec3(0.05, 0.0, 0.5 * length + 0.01), n), 0.01, 1e-12);  // ahead of the nose
  EXPECT_NEAR(n.z(), 1.0, 1e-12);
  EXPECT_NEAR(b.signed_distance(Vec3(0.0, a + 0.02, 0.0), n), 0.02, 1e-12);              // beside the side
  EXPECT_NEAR(n.y(), 1.0, 1e-12);
  EXPECT_NEAR(b.signed_distance(Vec3(a + 0.03, 0.0, 0.5 * length + 0.04), n), 0.05, 1e-12);  // off the rim
  EXPECT_NEAR(n.x(), 0.6, 1e-12);
  EXPECT_NEAR(n.z(), 0.8, 1e-12);
  EXPECT_NEAR(b.signed_distance(Vec3(0.0, 0.0, 0.5 * length - 0.001), n), -0.001, 1e-12);  // just inside
  // Turned to fly along -z: the nose is now below the centre of mass.
  RigidBody down = b;
  down.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Vec3::UnitX()));
  EXPECT_NEAR(down.nose_tip().z(), -0.5 * length, 1e-12);
  EXPECT_NEAR(down.signed_distance(Vec3(0.0, 0.0, -0.5 * length - 0.01), n), 0.01, 1e-12);
  EXPECT_NEAR(n.z(), -1.0, 1e-12);
}

TEST(RigidBody, HemisphericalNose) {
  MissileParams p;
  p.nose = NoseShape::Hemispherical;
  p.diameter_m = 0.2;
  const RigidBody b = make_missile(p);
  Vec3 n;
  // On the axis ahead of the cap: distance to the tip; at 45 degrees: radial from the cap centre.
  EXPECT_NEAR(b.signed_distance(b.nose_tip() + Vec3(0, 0, 0.01), n), 0.01, 1e-12);
  const Vec3 cap_centre(0, 0, b.nose_base_z);
  const Vec3 dir = Vec3(1, 0, 1).normalized();
  EXPECT_NEAR(b.signed_distance(cap_centre + dir * 0.13, n), 0.03, 1e-12);
  EXPECT_NEAR((n - dir).norm(), 0.0, 1e-12);
}

// A DE hits the flat nose of a free missile head-on: a linear spring K_n = E R
// between m and M, so the contact lasts pi sqrt(m M / ((m + M) K_n)), momentum is
// conserved, and the exchange is elastic.
TEST(RigidBody, DeHitsMissileNoseHeadOn) {
  Simulation sim = test::empty_simulation(1e8);
  sim.params.simulation.dt_safety = 0.02;
  RigidBody b = flat_missile(0.05, 0.05);
  b.tan_friction = 0.0;
  const double r = 0.01, v0 = 2.0;
  sim.particles.add(Vec3(0, 0, b.nose_base_z + r + 0.0005), r, 2400, Material::Concrete, false, Vec3(0, 0, -v0));
  sim.bodies.push_back(b);
  sim.initialise();
  const double m = sim.particles.mass[0], M = b.mass, kn = 1e8 * r;
  const double expected = kPi * std::sqrt(m * M / ((m + M) * kn));
  double start = -1, end = -1;
  for (int s = 0; s < 400000 && end < 0; ++s) {
    sim.step();
    Vec3 n;
    const double gap = sim.bodies[0].signed_distance(sim.particles.position[0], n) - r;
    if (gap < 0 && start < 0) start = sim.time;
    if (gap >= 0 && start >= 0) end = sim.time;
  }
  ASSERT_GT(end, 0);
  EXPECT_NEAR(end - start, expected, 0.01 * expected);
  const double p_total = m * sim.particles.velocity[0].z() + M * sim.bodies[0].velocity.z();
  EXPECT_NEAR(p_total, -m * v0, 1e-12 * m * v0);
  // Elastic head-on collision: v_de' = (m - M)/(m + M) v0.
  EXPECT_NEAR(sim.particles.velocity[0].z(), -(m - M) / (m + M) * v0, 0.005 * v0);
  EXPECT_NEAR(sim.bodies[0].angular_velocity.norm(), 0.0, 1e-12);
}

// A missile flies at a DE at rest from 40 skins away: only the missile's contact
// list is rebuilt on the way (the DE pair list of the first build is kept), and the
// DE feels it first when the missile has crossed the gap, at t = gap / v0.
TEST(RigidBody, MovingMissileRebuildsItsOwnContactsOnly) {
  Simulation sim = test::empty_simulation(1e8);
  sim.params.simulation.dt_safety = 0.05;
  RigidBody b = flat_missile(0.05, 0.05);
  b.tan_friction = 0.0;
  const double r = 0.01, v0 = 20.0, skin = 1e-4, gap = 40 * skin;
  sim.params.simulation.skin_m = skin;
  sim.particles.add(Vec3(0, 0, b.nose_base_z + r + gap), r, 2400, Material::Concrete, false);
  sim.particles.add(Vec3(0.1, 0, b.nose_base_z + r + gap), r, 2400, Material::Concrete, false);  // far from it
  b.velocity = Vec3(0, 0, v0);
  sim.bodies.push_back(b);
  sim.initialise();
  ASSERT_EQ(sim.rebuild_count, 1);
  double first_touch = -1;
  while (first_touch < 0 && sim.time < 2.0 * gap / v0) {
    sim.step();
    if (sim.particles.velocity[0].z() != 0.0) first_touch = sim.time;
  }
  ASSERT_GT(first_touch, 0);
  // Step n computes the forces at t = n dt, the first with the nose past the gap
  // (n dt > gap / v0), and ends at (n + 1) dt: gap / v0 + dt < first_touch <= gap / v0 + 2 dt.
  EXPECT_GT(first_touch, gap / v0 + sim.dt);
  EXPECT_LE(first_touch, gap / v0 + 2.0 * sim.dt * (1.0 + 1e-9));
  EXPECT_EQ(sim.rebuild_count, 1);
  // The missile moved 40 skins: at least 20 rebuilds of its list (skin / (v0 dt) steps each, less the DEs' bound).
  EXPECT_GE(sim.body_rebuild_count, 20);
  EXPECT_EQ(sim.particles.velocity[1].norm(), 0.0);
}

// A wall moving at constant speed pushes a DE: the boundary work equals the
// kinetic energy the DE ends up with (plus what the contact still stores).
TEST(Walls, MovingWallWorkBalancesKineticEnergy) {
  Simulation sim = test::empty_simulation(1e8);
  sim.params.simulation.dt_safety = 0.05;
  const double r = 0.01;
  sim.particles.add(Vec3(0, 0, r + 1e-4), r, 2400, Material::Concrete, false);
  Wall w = test::plane(Vec3::Zero(), Vec3::UnitZ());
  w.velocity = Vec3(0, 0, 1.0);
  sim.walls.push_back(w);
  sim.initialise();
  for (int s = 0; s < 20000; ++s) sim.step();
  const EnergySnapshot e = sim.energy_snapshot();
  EXPECT_GT(sim.particles.velocity[0].z(), 1.9);  // elastic bounce off a wall at 1 m/s: ~2 m/s
  EXPECT_NEAR(e.kinetic + e.elastic, e.ledger.boundary_work, 0.005 * e.ledger.boundary_work);
}

}  // namespace
}  // namespace demcrete
