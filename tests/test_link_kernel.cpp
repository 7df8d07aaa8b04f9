// The vectorised part of the force loop (core/link_kernel.cpp) against the
// scalar law functions of laws/concrete_law.hpp, and the time-balanced block
// loop (core/parallel.hpp) it runs in.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

#include "core/link_kernel.hpp"
#include "core/parallel.hpp"
#include "laws/interaction_step.hpp"
#include "laws/contact_law.hpp"
#include "laws/steel_law.hpp"

namespace demcrete {
namespace {

ConcreteParams test_concrete() {
  ConcreteParams p;  // the calibrated defaults
  return p;
}

// DE 0 at the origin, DEs 1..16 around it at about touching distance, with
// random velocities and spins; one link 0-l per lane.
struct KernelCase {
  std::vector<Vec3> x, v, w;
  std::vector<double> r;
  LinkKernelContext context{};
  LinkBatch batch;
  ConcreteMaterial material{};

  KernelCase(double strain, double shear_scale, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    x.push_back(Vec3::Zero());
    r.push_back(0.005);
    for (int l = 0; l < kLinkBatch; ++l) {
      Vec3 dir(u(rng), u(rng), u(rng));
      dir.normalize();
      const double rj = 0.004 + 0.002 * (0.5 + 0.5 * u(rng));
      r.push_back(rj);
      x.push_back(dir * (0.005 + rj));  // touching at t = 0: D_init = R_i + R_j
    }
    for (std::size_t p = 0; p < x.size(); ++p) {
      v.push_back(Vec3(u(rng), u(rng), u(rng)) * 0.05);
      w.push_back(Vec3(u(rng), u(rng), u(rng)) * 5.0);
    }
    material = concrete_material(test_concrete(), std::tan(deg_to_rad(test_concrete().friction_deg)));
    context.position = as_doubles(x.data());
    context.velocity = as_doubles(v.data());
    context.angular_velocity = as_doubles(w.data());
    context.radius = r.data();
    context.step = 1e-7;
    context.concrete = material;
    context.inverse_ks_over_kn = 1.0 / test_concrete().ks_over_kn;
    context.inverse_beta = 1.0 / test_concrete().rolling_stiffness;
    batch.count = kLinkBatch;
    for (int l = 0; l < kLinkBatch; ++l) {
      batch.first[l] = 0;
      batch.second[l] = static_cast<Index>(l + 1);
      // D_init such that the link is at the given strain now (< 0: compressed).
      batch.d_init[l] = (x[l + 1] - x[0]).norm() / (1.0 + strain);
      batch.lane[l] = kVirginLink;
      batch.touch[l] = 0.0;
      batch.contact_young[l] = 1.0;
      for (int a = 0; a < 3; ++a) {
        batch.shear_before[a][l] = shear_scale * u(rng);
        batch.moment_before[a][l] = 1e-3 * shear_scale * u(rng);
      }
      batch.normal_force_before[l] = 0.0;
    }
  }
};

Vec3 lane(const double (&a)[3][kLinkBatch], int l) { return Vec3(a[0][l], a[1][l], a[2][l]); }

TEST(LinkKernel, ElasticLanesMatchTheScalarLawBitForBit) {
  // Small strain, small shear: every lane stays on AB/AE inside its limit.
  KernelCase k(-1e-5, 1.0, 1);
  link_batch_kernel(k.context, k.batch);
  for (int l = 0; l < kLinkBatch; ++l) {
    const LinkBatch& b = k.batch;
    ASSERT_EQ(b.fast[l], kVirginLink) << "lane " << l;
    // The law functions, fed with the kernel's kinematics.
    const double ri = k.r[0], rj = k.r[l + 1];
    const ConcreteLinkConstants c = concrete_link_constants(ri, rj, b.d_init[l], k.material);
    LinkHistory h;
    const double force = concrete_normal_force(c, h, b.distance[l] - b.d_init[l]);
    EXPECT_EQ(h.state, LinkState::Elastic);
    Vec3 shear = lane(b.shear, l), moment = lane(b.moment, l);
    const ShearMomentOutcome sm = concrete_shear_moment(c, force, shear, moment, lane(b.tangential_increment, l),
                                                        lane(b.rotation_increment, l));
    EXPECT_FALSE(sm.slid);
    EXPECT_EQ(b.normal_force_after[l], force);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(b.shear_after[a][l], shear[a]);
      EXPECT_EQ(b.moment_after[a][l], moment[a]);
    }
    // Dissipated: the trapezoid work minus the change of K_n u^2/2 (round-off: the
    // branch is linear), plus the moment's slip.
    const double u = b.distance[l] - b.d_init[l], u_prev = b.distance_prev[l] - b.d_init[l];
    const double normal_dissipated =
        0.5 * (0.0 + force) * (u - u_prev) - (0.5 * c.normal_stiffness * u * u - 0.5 * c.normal_stiffness * u_prev * u_prev);
    EXPECT_EQ(b.plastic[l], normal_dissipated + sm.moment_dissipated);
    // Forces: -F n + F_s on j, the opposite on i; torques -(a_i n x F_s + M) on i.
    const Vec3 n = lane(b.normal, l);
    const Vec3 f = -force * n + shear;
    for (int a = 0; a < 3; ++a) EXPECT_EQ(b.force_on_second[a][l], f[a]);
    const Vec3 ti = -(b.lever_i[l] * n.cross(shear) + moment);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(b.torque_on_first[a][l], ti[a]);
    // Kinematics by hand: n and D from the positions, D(t - dt) from x - v dt.
    const Vec3 branch = k.x[l + 1] - k.x[0];
    const double tolerance = 1e-14 * b.distance[l];  // round-off of a few operations
    EXPECT_NEAR(b.distance[l], branch.norm(), tolerance);
    EXPECT_NEAR((n - branch.normalized()).norm(), 0.0, 1e-15);
    const Vec3 back = branch - (k.v[l + 1] - k.v[0]) * k.context.step;
    EXPECT_NEAR(b.distance_prev[l], back.norm(), tolerance);
    // The turned shear lies in the tangent plane.
    EXPECT_NEAR(lane(b.shear, l).dot(n), 0.0, 1e-14 * lane(b.shear, l).norm() + 1e-300);
    // a_i + a_j = D, a_i - a_j = R_i - R_j.
    EXPECT_NEAR(b.lever_i[l] + b.lever_j[l], b.distance[l], tolerance);
    EXPECT_NEAR(b.lever_i[l] - b.lever_j[l], ri - rj, tolerance);
  }
}

TEST(LinkKernel, LanesLeavingTheElasticBranchAreLeftToTheGeneralLaw) {
  // Compressed by 1 % of D_init: past delta1 = F_c1/K_n (for two radii R,
  // delta1/D_init = pi sigma_c1/(2 E), a few 1e-3 with the defaults): onto BC.
  {
    KernelCase k(-0.01, 1.0, 2);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "compressed lane " << l;
  }
  // Stretched past w_t = gamma_t F_c1/K_n: softening, not the fast path.
  {
    KernelCase k(0.01, 1.0, 3);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "stretched lane " << l;
  }
  // A shear far past C S_int: sliding.
  {
    KernelCase k(-1e-5, 1e9, 4);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "sliding lane " << l;
  }
  // Not virgin (a contact, a rebar link, a link with a history): never fast.
  {
    KernelCase k(-1e-5, 1.0, 5);
    for (int l = 0; l < kLinkBatch; ++l) k.batch.lane[l] = l % 2 ? kVirginLink : kGeneralLane;
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], l % 2 ? kVirginLink : kGeneralLane) << "lane " << l;
  }
}

// Links cracked in tension (Softening, w_max > 0, never past delta1), each lane at
// an opening u = D - D_init and a w_max in units of its own w_t. Returns each
// lane's history, as the force loop holds it before the step.
std::vector<LinkHistory> make_cracked(KernelCase& k, const double (&opening_wt)[kLinkBatch],
                                      const double (&max_wt)[kLinkBatch]) {
  std::vector<LinkHistory> history(kLinkBatch);
  k.batch.has_cracked = true;
  for (int l = 0; l < kLinkBatch; ++l) {
    const double ri = k.r[0], rj = k.r[l + 1];
    const double distance = (k.x[l + 1] - k.x[0]).norm();
    const double w_t = concrete_link_constants(ri, rj, distance, k.material).tensile_opening;  // F_t / K_n
    k.batch.d_init[l] = distance - opening_wt[l] * w_t;
    k.batch.lane[l] = kCrackedLink;
    k.batch.max_opening_before[l] = max_wt[l] * w_t;
    LinkHistory& h = history[l];
    h.kind = InteractionKind::ConcreteLink;
    h.state = LinkState::Softening;
    h.flags = kEverSoftened | kWasCohesive;
    h.d_init = k.batch.d_init[l];
    h.max_opening = k.batch.max_opening_before[l];
    // The force at the last step on its own branch: the law at the same opening.
    LinkHistory probe = h;
    const ConcreteLinkConstants c = concrete_link_constants(ri, rj, h.d_init, k.material);
    k.batch.normal_force_before[l] = concrete_normal_force(c, probe, opening_wt[l] * w_t);
  }
  return history;
}

TEST(LinkKernel, CrackedLanesMatchTheGeneralLawBitForBit) {
  // On the softening line (u past w_max > w_t), on the secant below w_max, and
  // closed (u < 0, above -delta1 = -10 w_t with gamma_t = 0.1), with a shear
  // inside the limit.
  const double opening_wt[kLinkBatch] = {1.5, 2.0, 3.0, 5.5, 1.0, 0.5, 0.1, 2.5,
                                         -0.5, -2.0, -5.0, 1.2, 4.0, 0.8, -0.1, 3.5};
  const double max_wt[kLinkBatch] = {1.2, 1.5, 2.0, 5.0, 4.0, 3.0, 2.0, 5.0,
                                     3.0, 1.5, 2.0, 1.1, 3.9, 1.0, 4.5, 3.6};
  KernelCase k(0.0, 1.0, 11);
  std::vector<LinkHistory> history = make_cracked(k, opening_wt, max_wt);
  link_batch_kernel(k.context, k.batch);
  const InteractionLaw law = interaction_law(test_concrete(), SteelParams{}, k.material.tan_friction);
  int softened = 0;
  for (int l = 0; l < kLinkBatch; ++l) {
    const LinkBatch& b = k.batch;
    ASSERT_EQ(b.fast[l], kCrackedLink) << "lane " << l;
    // The general path, fed with the kernel's kinematics (as the force loop does).
    InteractionKinematics q;
    q.distance = b.distance[l];
    q.distance_prev = b.distance_prev[l];
    q.tangential_increment = lane(b.tangential_increment, l);
    q.rotation_increment = lane(b.rotation_increment, l);
    q.radius_i = b.radius_i[l];
    q.radius_j = b.radius_j[l];
    q.contact_young = k.material.young_pa;
    LinkHistory h = history[l];
    Vec3 shear = lane(b.shear, l), moment = lane(b.moment, l);
    double normal_force = b.normal_force_before[l];
    InteractionEnergy energy;
    ASSERT_TRUE(interaction_step(law, q, h, shear, moment, normal_force, energy));
    ASSERT_EQ(h.state, LinkState::Softening) << "lane " << l;
    EXPECT_EQ(b.normal_force_after[l], normal_force) << "lane " << l;
    EXPECT_EQ(b.max_opening_after[l], h.max_opening) << "lane " << l;
    softened += b.max_opening_after[l] > b.max_opening_before[l];
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(b.shear_after[a][l], shear[a]);
      EXPECT_EQ(b.moment_after[a][l], moment[a]);
    }
    EXPECT_EQ(energy.friction, 0.0);
    EXPECT_EQ(b.plastic[l], energy.plastic) << "lane " << l;
    EXPECT_EQ(b.stored[l], energy.stored) << "lane " << l;
    const Vec3 n = lane(b.normal, l);
    const Vec3 f = -normal_force * n + shear;
    for (int a = 0; a < 3; ++a) EXPECT_EQ(b.force_on_second[a][l], f[a]);
    // The force by hand: tension on the softening line F_t - (K_n/zeta)(u - w_t)
    // past w_max, the secant F(w_max) u / w_max below it, K_n u when closed.
    const ConcreteLinkConstants c = concrete_link_constants(b.radius_i[l], b.radius_j[l], b.d_init[l], k.material);
    const double u = b.distance[l] - b.d_init[l], w_max = b.max_opening_before[l];
    const double on_line = [&](double w) { return c.tensile_strength - c.softening_stiffness * (w - c.tensile_opening); }(
        std::max(u, w_max));
    const double expected = u <= 0.0 ? c.normal_stiffness * u : u >= w_max ? on_line : on_line / w_max * u;
    EXPECT_NEAR(normal_force, expected, 1e-9 * c.tensile_strength) << "lane " << l;
  }
  EXPECT_GE(softened, 5);  // the lanes past w_max moved it on
}

TEST(LinkKernel, CrackedLanesLeavingTheirBranchesAreLeftToTheGeneralLaw) {
  // Past w_r = w_t (1 + zeta) = 6 w_t (broken), past delta1 = 10 w_t in
  // compression (onto BC), or sliding: the general path.
  const double opening_wt[kLinkBatch] = {6.5, 7.0, 10.0, 50.0, -10.5, -12.0, -20.0, -11.0,
                                         6.5, 7.0, 10.0, 50.0, -10.5, -12.0, -20.0, -11.0};
  double max_wt[kLinkBatch];
  for (double& w : max_wt) w = 2.0;
  {
    KernelCase k(0.0, 1.0, 12);
    make_cracked(k, opening_wt, max_wt);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "lane " << l;
  }
  {
    const double inside[kLinkBatch] = {1.5, 2.0, 3.0, 5.5, 1.0, 0.5, 0.1, 2.5, -0.5, -2.0, -5.0, 1.2, 4.0, 0.8, -0.1, 3.5};
    KernelCase k(0.0, 1e9, 13);  // a shear far past C S_int
    make_cracked(k, inside, max_wt);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "sliding lane " << l;
  }
}

TEST(LinkKernel, ContactLanesMatchFrictionalContactBitForBit) {
  // Contacts touching at 0.1 % of their distance (overlap > 0) with a stored shear
  // both below and far above the Coulomb limit, and contacts 1 % apart.
  for (double shear_scale : {1.0, 1e7}) {
    KernelCase k(0.0, shear_scale, 6);
    const double young = 30e9;
    k.batch.has_contact = true;
    for (int l = 0; l < kLinkBatch; ++l) {
      k.batch.lane[l] = kSimpleContact;
      const double distance = (k.x[l + 1] - k.x[0]).norm();
      k.batch.touch[l] = l % 4 == 3 ? 0.99 * distance : 1.001 * distance;
      k.batch.contact_young[l] = young;
    }
    link_batch_kernel(k.context, k.batch);
    const double ks_over_kn = test_concrete().ks_over_kn;
    for (int l = 0; l < kLinkBatch; ++l) {
      const LinkBatch& b = k.batch;
      const double ri = k.r[0], rj = k.r[l + 1];
      const double kn = young * 0.5 * (ri + rj), ks = ks_over_kn * kn;
      const Vec3 stored(b.shear_before[0][l], b.shear_before[1][l], b.shear_before[2][l]);
      if (l % 4 == 3) {
        ASSERT_EQ(b.fast[l], kSeparatedContact) << "lane " << l;
        EXPECT_EQ(b.friction[l], 0.5 * stored.squaredNorm() / (ks_over_kn * kn));  // the stored shear slips away
        continue;
      }
      ASSERT_EQ(b.fast[l], kSimpleContact) << "lane " << l;
      Vec3 shear = lane(b.shear, l);
      const double overlap = b.touch[l] - b.distance[l];
      const ContactOutcome out = frictional_contact(overlap, shear, lane(b.tangential_increment, l), kn, ks,
                                                    k.material.tan_friction);
      EXPECT_EQ(b.normal_force_after[l], out.normal_force);
      EXPECT_EQ(b.friction[l], out.dissipated);
      if (shear_scale > 1.0) {
        EXPECT_GT(out.dissipated, 0.0);  // it slid
      }
      for (int a = 0; a < 3; ++a) EXPECT_EQ(b.shear_after[a][l], shear[a]);
      EXPECT_EQ(b.stored[l], 0.5 * kn * overlap * overlap + 0.5 * shear.squaredNorm() / ks);
      // Coulomb: |F_s| <= -F tan(phi), to round-off.
      EXPECT_LE(shear.norm(), -out.normal_force * k.material.tan_friction * (1 + 1e-12));
      // A contact keeps its stored moment; torques from the shear and it.
      const Vec3 moment(b.moment_before[0][l], b.moment_before[1][l], b.moment_before[2][l]);
      const Vec3 n = lane(b.normal, l);
      const Vec3 tj = moment - b.lever_j[l] * n.cross(shear);
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(b.moment_after[a][l], moment[a]);
        EXPECT_EQ(b.torque_on_second[a][l], tj[a]);
      }
    }
  }
}

// Every lane a rebar link that has never yielded (SteelParams defaults).
void make_rebar(KernelCase& k, double force_before) {
  k.context.steel = SteelParams{};
  k.batch.has_rebar = true;
  for (int l = 0; l < kLinkBatch; ++l) {
    k.batch.lane[l] = kElasticRebar;
    k.batch.normal_force_before[l] = force_before;
  }
}

TEST(LinkKernel, ElasticRebarLanesMatchTheSteelLawBitForBit) {
  KernelCase k(-1e-5, 1.0, 7);
  make_rebar(k, -150.0);
  link_batch_kernel(k.context, k.batch);
  const SteelParams steel;
  for (int l = 0; l < kLinkBatch; ++l) {
    const LinkBatch& b = k.batch;
    ASSERT_EQ(b.fast[l], kElasticRebar) << "lane " << l;
    const double ri = k.r[0], rj = k.r[l + 1];
    const SteelLinkConstants c = steel_link_constants(ri, rj, b.d_init[l], steel);
    LinkHistory h;
    h.kind = InteractionKind::SteelLink;
    const LinkHistory before = h;
    const double u = b.distance[l] - b.d_init[l], u_prev = b.distance_prev[l] - b.d_init[l];
    const double stored_before = steel_stored_energy(c, before, u_prev);
    const double force = steel_normal_force(c, h, u);
    EXPECT_EQ(h.state, LinkState::Elastic);
    // By hand: F = E_s R_avg u, below the yield force sigma_y pi min(R)^2.
    EXPECT_NEAR(force, steel.young_pa * 0.5 * (ri + rj) * u, 1e-12 * std::abs(force));
    EXPECT_LT(std::abs(force), steel.yield_pa * kPi * std::min(ri, rj) * std::min(ri, rj));
    Vec3 shear = lane(b.shear, l), moment = lane(b.moment, l);
    const ShearMomentOutcome sm =
        steel_shear_moment(c, shear, moment, lane(b.tangential_increment, l), lane(b.rotation_increment, l));
    EXPECT_EQ(sm.sliding_dissipated, 0.0);
    EXPECT_EQ(sm.moment_dissipated, 0.0);
    const double stored_after = steel_stored_energy(c, h, u);
    EXPECT_EQ(b.normal_force_after[l], force);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(b.shear_after[a][l], shear[a]);
      EXPECT_EQ(b.moment_after[a][l], moment[a]);
    }
    const double normal_dissipated = 0.5 * (-150.0 + force) * (u - u_prev) - (stored_after - stored_before);
    EXPECT_EQ(b.plastic[l], normal_dissipated + sm.moment_dissipated);
    EXPECT_EQ(b.stored[l], stored_after + 0.5 * shear.squaredNorm() * (1.0 / c.shear_stiffness) +
                               0.5 * moment.squaredNorm() * (1.0 / c.rolling_stiffness));
    const Vec3 n = lane(b.normal, l);
    const Vec3 f = -force * n + shear;
    const Vec3 ti = -(b.lever_i[l] * n.cross(shear) + moment);
    const Vec3 tj = moment - b.lever_j[l] * n.cross(shear);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(b.force_on_second[a][l], f[a]);
      EXPECT_EQ(b.torque_on_first[a][l], ti[a]);
      EXPECT_EQ(b.torque_on_second[a][l], tj[a]);
    }
  }
}

TEST(LinkKernel, RebarLanesThatYieldBreakOrSlideAreLeftToTheGeneralLaw) {
  // Stretched by 1 %: past F_y/K_n = sigma_y pi r^2/(E_s R_avg), about 3e-3 of D_init here.
  {
    KernelCase k(0.01, 1.0, 8);
    make_rebar(k, 0.0);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "yielding lane " << l;
  }
  // Past the rupture strain (10 %): it breaks.
  {
    KernelCase k(0.2, 1.0, 9);
    make_rebar(k, 0.0);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "breaking lane " << l;
  }
  // A shear far past F_y/sqrt(3).
  {
    KernelCase k(-1e-5, 1e9, 10);
    make_rebar(k, 0.0);
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l) EXPECT_EQ(k.batch.fast[l], kGeneralLane) << "sliding lane " << l;
  }
  // Mixed with concrete links in one batch: each lane by its own law.
  {
    KernelCase k(-1e-5, 1.0, 11);
    make_rebar(k, 0.0);
    for (int l = 0; l < kLinkBatch; l += 2) k.batch.lane[l] = kVirginLink;
    link_batch_kernel(k.context, k.batch);
    for (int l = 0; l < kLinkBatch; ++l)
      EXPECT_EQ(k.batch.fast[l], l % 2 ? kElasticRebar : kVirginLink) << "lane " << l;
    // The rebar lanes carry the steel's stiffness, E_s/E of the concrete's.
    const ConcreteLinkConstants c = concrete_link_constants(k.r[0], k.r[2], k.batch.d_init[1], k.material);
    const double concrete_force = c.normal_stiffness * (k.batch.distance[1] - k.batch.d_init[1]);
    EXPECT_NEAR(k.batch.normal_force_after[1] / concrete_force, SteelParams{}.young_pa / test_concrete().young_pa,
                1e-9);
  }
}

TEST(ParallelBlocks, TimedBlocksRunOnceEachInContiguousRunsOfEqualCost) {
  // 10 blocks of 4 items; item cost from the prefix at the first call.
  const std::size_t n = 38, block = 4, nb = block_count(n, block);
  std::vector<unsigned> prefix(n + 1);
  for (std::size_t i = 0; i <= n; ++i) prefix[i] = static_cast<unsigned>(3 * i);  // 3 + 1 per item
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    std::vector<double> cost;  // wrong size: started from the prefix
    std::vector<int> runs(nb, 0), owner(nb, -1);
    for_blocks_timed(n, block, prefix, cost, [&](std::size_t begin, std::size_t end, std::size_t b) {
      EXPECT_EQ(begin, b * block);
      EXPECT_EQ(end, std::min(n, begin + block));
#pragma omp atomic
      ++runs[b];
      owner[b] = omp_get_thread_num();
    });
    ASSERT_EQ(cost.size(), nb);
    for (std::size_t b = 0; b < nb; ++b) {
      EXPECT_EQ(runs[b], 1) << threads << " threads, block " << b;
      EXPECT_GT(cost[b], 0.0);  // now the measured seconds
      if (b > 0) {
        EXPECT_LE(owner[b - 1], owner[b]);  // contiguous runs, in thread order
      }
    }
  }
  // Given costs {1, 1, 1, 1, 4} and 2 threads: blocks 0-3 to one thread, 4 to the other.
  omp_set_num_threads(2);
  std::vector<double> cost{1, 1, 1, 1, 4};
  std::vector<int> owner(5, -1);
  std::vector<unsigned> no_work(21, 0);
  int threads_seen = 0;
  for_blocks_timed(20, 4, no_work, cost, [&](std::size_t, std::size_t, std::size_t b) {
    owner[b] = omp_get_thread_num();
#pragma omp atomic write
    threads_seen = omp_get_num_threads();
  });
  if (threads_seen == 2) {
    for (std::size_t b = 0; b < 4; ++b) EXPECT_EQ(owner[b], 0);
    EXPECT_EQ(owner[4], 1);
  }
  omp_set_num_threads(omp_get_num_procs());
}

}  // namespace
}  // namespace demcrete
