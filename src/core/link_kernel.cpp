#include "core/link_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/target_clones.hpp"
#include "laws/steel_law.hpp"

namespace demcrete {

namespace {

// The forces and torques of lane l from its normal force f_n, its shear g and
// moment q after the step: on j, -F n + F_s; torques -(a_i n x F_s + M) on i,
// M - a_j n x F_s on j. `ok` false keeps what the lane holds.
[[gnu::always_inline]] inline void set_forces(LinkBatch& b, int l, double f_n, double g0, double g1, double g2,
                                              double q0, double q1, double q2, bool ok = true) {
  const double n0 = b.normal[0][l], n1 = b.normal[1][l], n2 = b.normal[2][l];
  const double lever_i = b.lever_i[l], lever_j = b.lever_j[l];
  const double c0 = n1 * g2 - n2 * g1, c1 = n2 * g0 - n0 * g2, c2 = n0 * g1 - n1 * g0;
  auto set = [ok, l](double (&a)[3][kLinkBatch], double x0, double x1, double x2) {
    a[0][l] = ok ? x0 : a[0][l];
    a[1][l] = ok ? x1 : a[1][l];
    a[2][l] = ok ? x2 : a[2][l];
  };
  set(b.force_on_second, -f_n * n0 + g0, -f_n * n1 + g1, -f_n * n2 + g2);
  set(b.torque_on_first, -(lever_i * c0 + q0), -(lever_i * c1 + q1), -(lever_i * c2 + q2));
  set(b.torque_on_second, q0 - lever_j * c0, q1 - lever_j * c1, q2 - lever_j * c2);
  set(b.shear_after, g0, g1, g2);
  set(b.moment_after, q0, q1, q2);
  b.normal_force_after[l] = ok ? f_n : b.normal_force_after[l];
}

// limited_spring_increment's arithmetic for lane l's moment (the stored one, turned
// with the frame) with stiffness k_r and limit |M| <= limit: scaled back to the
// limit if over it, then M - k_r dtheta, scaled back again; and the slip of both.
// Every quotient is computed in every lane, from a safe denominator where its
// lane does not use it, and the result selected.
struct LimitedMoment {
  double m0, m1, m2;  // N m, after the step
  double dissipated;  // J
};
[[gnu::always_inline]] inline LimitedMoment limited_moment(const LinkBatch& b, int l, double kr, double limit) {
  const double limit2 = limit * limit;
  const double m0 = b.moment[0][l], m1 = b.moment[1][l], m2 = b.moment[2][l];
  const double before2 = m0 * m0 + m1 * m1 + m2 * m2;
  const bool over_before = before2 > limit2;
  const bool stiff = kr > 0.0;
  const double slip_before = over_before & stiff ? 0.5 * (before2 - limit2) / (stiff ? kr : 1.0) : 0.0;
  const double scale_before = over_before ? limit / std::sqrt(over_before ? before2 : 1.0) : 1.0;
  double mt0 = over_before ? m0 * scale_before : m0;
  double mt1 = over_before ? m1 * scale_before : m1;
  double mt2 = over_before ? m2 * scale_before : m2;
  mt0 += -kr * b.rotation_increment[0][l];
  mt1 += -kr * b.rotation_increment[1][l];
  mt2 += -kr * b.rotation_increment[2][l];
  const double after2 = mt0 * mt0 + mt1 * mt1 + mt2 * mt2;
  const double magnitude = std::sqrt(after2);
  const bool over_after = (after2 > limit2) & (magnitude > limit);
  const double slip_after = over_after & stiff ? limit * (magnitude - limit) / (stiff ? kr : 1.0) : 0.0;
  const double scale_after = over_after ? limit / (over_after ? magnitude : 1.0) : 1.0;
  return {over_after ? mt0 * scale_after : mt0, over_after ? mt1 * scale_after : mt1,
          over_after ? mt2 * scale_after : mt2, slip_before + slip_after};
}

// The rest of a concrete link's step once its normal force is known, with
// interaction_step's arithmetic: the shear and the moment (concrete_shear_moment's,
// in the frame the first loop turned them into), the energies (the trapezoid work
// of the normal spring less the change of its stored energy, plus the moment's
// slip), the forces and torques. Writes lane l where `keep`; false when the shear
// slides past max(0, C S_int - F tan(phi)) (the general path takes such a lane).
[[gnu::always_inline]] inline bool link_shear_moment(const LinkKernelContext& c, LinkBatch& b, int l, double force,
                                                     double stored_before, double stored_after, double opening,
                                                     double opening_prev, double kn, double inverse_kn,
                                                     double section, double mean_radius, bool keep) {
  const ConcreteMaterial& m = c.concrete;
  const double s0 = b.shear[0][l], s1 = b.shear[1][l], s2 = b.shear[2][l];
  const double ks = m.ks_over_kn * kn;
  const double shear_limit = std::max(0.0, m.cohesion_pa * section - force * m.tan_friction);
  const double si0 = -ks * b.tangential_increment[0][l], si1 = -ks * b.tangential_increment[1][l],
               si2 = -ks * b.tangential_increment[2][l];
  const double st0 = s0 + si0, st1 = s1 + si1, st2 = s2 + si2;
  const bool slides = st0 * st0 + st1 * st1 + st2 * st2 > shear_limit * shear_limit;
  // Moment: limit eta |F| R_avg, stiffness k_r.
  const double kr = m.rolling_stiffness * ks * mean_radius * mean_radius;
  const LimitedMoment mt = limited_moment(b, l, kr, m.moment_limit * std::abs(force) * mean_radius);
  const double mt0 = mt.m0, mt1 = mt.m1, mt2 = mt.m2, moment_dissipated = mt.dissipated;
  // Energies, as the general path computes them.
  const double inverse_ks = inverse_kn * c.inverse_ks_over_kn;
  const double inverse_mean_radius = m.young_pa * inverse_kn;
  const double inverse_kr = inverse_ks * c.inverse_beta * inverse_mean_radius * inverse_mean_radius;
  const double force_prev = b.normal_force_before[l];
  const double normal_work = 0.5 * (force_prev + force) * (opening - opening_prev);
  const double normal_dissipated = normal_work - (stored_after - stored_before);
  const double link_stored = stored_after + 0.5 * (st0 * st0 + st1 * st1 + st2 * st2) * inverse_ks +
                             0.5 * (mt0 * mt0 + mt1 * mt1 + mt2 * mt2) * inverse_kr;
  b.plastic[l] = keep ? normal_dissipated + moment_dissipated : b.plastic[l];
  b.friction[l] = keep ? 0.0 : b.friction[l];  // (a link's dissipation is in `plastic`)
  b.stored[l] = keep ? link_stored : b.stored[l];
  set_forces(b, l, force, st0, st1, st2, mt0, mt1, mt2, keep);
  return !slides;
}

// The kCrackedLink lanes, from the kinematics of the first loop: a concrete link
// cracked in tension (Softening, w_max > 0) and never past delta1, so that
// delta_p = 0 and w = u, which stays unbroken, off BC and inside its Mohr-Coulomb
// limit: concrete_normal_force on the softening line, its secant or AB, and
// concrete_stored_energy at this step's and the last step's positions (the
// history before the step for the latter), in interaction_step's order. Run only
// for the batches that hold one.
[[gnu::always_inline]] inline void cracked_lanes(const LinkKernelContext& c, LinkBatch& b, double compression_bound) {
  const ConcreteMaterial& m = c.concrete;
  const double half_pi = 0.5 * kPi;
#pragma omp simd
  for (int l = 0; l < kLinkBatch; ++l) {
    const double ri = b.radius_i[l], rj = b.radius_j[l];
    // concrete_link_constants
    const double mean_radius = 0.5 * (ri + rj);
    const double section = half_pi * (ri * ri + rj * rj);
    const double kn = m.young_pa * mean_radius;
    const double inverse_kn = 1.0 / kn;
    const double yield_force = m.sigma_c1_pa * section;
    const double yield_closure = yield_force * inverse_kn;
    const double tensile_strength = m.tension_ratio * yield_force;
    const double tensile_opening = tensile_strength * inverse_kn;
    const double rupture_opening = tensile_opening * m.rupture_factor;
    const double softening_stiffness = kn * m.inverse_softening;
    const double opening = b.distance[l] - b.d_init[l], opening_prev = b.distance_prev[l] - b.d_init[l];
    // w = u + delta_p with delta_p = 0 (never hardened); from D_init the same value.
    const double w = opening + 0.0, w_prev = opening_prev + 0.0;
    const double max_before = b.max_opening_before[l];
    bool ok = b.lane[l] == kCrackedLink;
    ok &= !(-opening > yield_closure * compression_bound) & !(-opening_prev > yield_closure * compression_bound);
    ok &= !(w > rupture_opening) & !(w_prev > rupture_opening);  // broken (also the probe at the last positions)
    // The secant through the tensile origin and (w_max, F(w_max)).
    const double secant = (tensile_strength - softening_stiffness * (max_before - tensile_opening)) /
                          (max_before > 0.0 ? max_before : 1.0);
    const bool softens = (w > tensile_opening) & (w >= max_before);
    const double force = w <= 0.0 ? kn * w
                         : softens ? tensile_strength - softening_stiffness * (w - tensile_opening)
                                   : secant * w;
    const bool softened_before = (w_prev > tensile_opening) & (w_prev >= max_before);
    const double force_at_prev = w_prev <= 0.0 ? kn * w_prev
                                 : softened_before ? tensile_strength - softening_stiffness * (w_prev - tensile_opening)
                                                   : secant * w_prev;
    const double stored_before = 0.5 * force_at_prev * w_prev;
    const double stored_after = 0.5 * force * w;
    ok &= link_shear_moment(c, b, l, force, stored_before, stored_after, opening, opening_prev, kn, inverse_kn,
                            section, mean_radius, ok);
    b.max_opening_after[l] = softens ? w : max_before;
    b.fast[l] = ok ? kCrackedLink : b.fast[l];
  }
}

// The kSimpleContact lanes, from the kinematics of the first loop: a frictional
// contact (frictional_contact, laws/contact_law.hpp), with K_n = E R_avg as
// contact_kn computes it; its moment stays as stored. Run only for the batches
// that hold one.
template <bool kContactMoment>
[[gnu::always_inline]] inline void contact_lanes(const LinkKernelContext& c, LinkBatch& b) {
  const ConcreteMaterial& m = c.concrete;
#pragma omp simd
  for (int l = 0; l < kLinkBatch; ++l) {
    const double ri = b.radius_i[l], rj = b.radius_j[l], distance = b.distance[l];
    const double s0 = b.shear[0][l], s1 = b.shear[1][l], s2 = b.shear[2][l];
    const double ti0 = b.tangential_increment[0][l], ti1 = b.tangential_increment[1][l],
                 ti2 = b.tangential_increment[2][l];
    const double contact_kn = b.contact_young[l] * 0.5 * (ri + rj);
    const double contact_ks = m.ks_over_kn * contact_kn;
    const bool contact_stiff = contact_ks > 0.0;
    const double overlap = b.touch[l] - distance;
    const double contact_force = -contact_kn * overlap;
    const double friction_limit = -contact_force * m.tan_friction;
    const double friction_limit2 = friction_limit * friction_limit;
    const double shear_before2 = s0 * s0 + s1 * s1 + s2 * s2;
    const bool slips_before = shear_before2 > friction_limit2;
    const double release = slips_before & contact_stiff
                               ? 0.5 * (shear_before2 - friction_limit2) / (contact_stiff ? contact_ks : 1.0)
                               : 0.0;
    const double shrink = slips_before ? friction_limit / std::sqrt(slips_before ? shear_before2 : 1.0) : 1.0;
    double sc0 = slips_before ? s0 * shrink : s0;
    double sc1 = slips_before ? s1 * shrink : s1;
    double sc2 = slips_before ? s2 * shrink : s2;
    sc0 -= contact_ks * ti0;
    sc1 -= contact_ks * ti1;
    sc2 -= contact_ks * ti2;
    const double contact_shear = std::sqrt(sc0 * sc0 + sc1 * sc1 + sc2 * sc2);
    const bool slides = contact_shear > friction_limit;
    const double slide = slides & contact_stiff
                             ? friction_limit * (contact_shear - friction_limit) / (contact_stiff ? contact_ks : 1.0)
                             : 0.0;
    const double cut = slides ? friction_limit / (slides ? contact_shear : 1.0) : 1.0;
    sc0 = slides ? sc0 * cut : sc0;
    sc1 = slides ? sc1 * cut : sc1;
    sc2 = slides ? sc2 * cut : sc2;
    // The moment (concrete.contact_moment): SPEC 3.3's spring and limit with the
    // contact's force, limited_spring_increment's arithmetic; otherwise it stays as
    // stored (zero).
    double q0 = b.moment_before[0][l], q1 = b.moment_before[1][l], q2 = b.moment_before[2][l];
    double rolling_dissipated = 0.0, rolling_stored = 0.0, kr = 0.0;
    if constexpr (kContactMoment) {
      const double mean_radius = 0.5 * (ri + rj);
      kr = m.rolling_stiffness * contact_ks * mean_radius * mean_radius;
      const LimitedMoment q = limited_moment(b, l, kr, m.moment_limit * std::abs(contact_force) * mean_radius);
      q0 = q.m0, q1 = q.m1, q2 = q.m2;
      rolling_dissipated = q.dissipated;
      const bool rolling_stiff = kr > 0.0;
      rolling_stored = rolling_stiff ? 0.5 * (q0 * q0 + q1 * q1 + q2 * q2) / (rolling_stiff ? kr : 1.0) : 0.0;
    }
    const double contact_dissipated = 0.0 + release + slide + rolling_dissipated;
    const double contact_stored =
        0.5 * contact_kn * overlap * overlap +
        (contact_stiff ? 0.5 * (sc0 * sc0 + sc1 * sc1 + sc2 * sc2) / (contact_stiff ? contact_ks : 1.0) : 0.0) +
        rolling_stored;
    // Apart: the stored (unturned) shear slips away, 1/2 |F_s|^2 / K_s.
    const double stored_shear2 = b.shear_before[0][l] * b.shear_before[0][l] +
                                 b.shear_before[1][l] * b.shear_before[1][l] +
                                 b.shear_before[2][l] * b.shear_before[2][l];
    const bool released = (stored_shear2 > 0.0) & (m.ks_over_kn > 0.0);
    const double stored_moment2 = b.moment_before[0][l] * b.moment_before[0][l] +
                                  b.moment_before[1][l] * b.moment_before[1][l] +
                                  b.moment_before[2][l] * b.moment_before[2][l];
    const bool rolled = kContactMoment & (stored_moment2 > 0.0) & (kr > 0.0);
    const double apart_dissipated =
        (released ? 0.5 * stored_shear2 / (released ? m.ks_over_kn * contact_kn : 1.0) : 0.0) +
        (rolled ? 0.5 * stored_moment2 / (rolled ? kr : 1.0) : 0.0);

    // A concrete contact pressed past delta1 = F_c1/K_n goes onto the compaction
    // envelope (concrete.contact_hardening): the general path takes it.
    const double section = 0.5 * kPi * (ri * ri + rj * rj);
    const bool compacts = m.contact_hardening & !m.brittle & (b.contact_young[l] == m.young_pa);
    const bool hardens = compacts & (overlap > m.sigma_c1_pa * section * (1.0 / contact_kn));
    const bool contact = b.lane[l] == kSimpleContact;
    const bool apart = distance >= b.touch[l];
    const bool elastic = contact & (apart | !hardens);
    b.fast[l] = contact ? (apart ? kSeparatedContact : hardens ? kGeneralLane : kSimpleContact) : b.fast[l];
    b.friction[l] = elastic ? (apart ? apart_dissipated : contact_dissipated) : b.friction[l];
    b.stored[l] = elastic ? contact_stored : b.stored[l];
    set_forces(b, l, contact_force, sc0, sc1, sc2, q0, q1, q2, elastic);
  }
}

}  // namespace

DEMCRETE_TARGET_CLONES
void link_batch_kernel(const LinkKernelContext& c, LinkBatch& b) {
  const double* const x = c.position;
  const double* const v = c.velocity;
  const double* const w = c.angular_velocity;
  const double step = c.step;
  const ConcreteMaterial& m = c.concrete;
  const double half_pi = 0.5 * kPi;
  // The brittle law has no BC: its compression is unbounded (x 1 keeps the bits).
  const double compression_bound = m.brittle ? std::numeric_limits<double>::infinity() : 1.0;

  // (3 i in 32 bits: fewer than 1.4e9 DEs, which would take over 1 TB of memory.)
#pragma omp simd
  for (int l = 0; l < kLinkBatch; ++l) {
    const Index i = b.first[l], j = b.second[l];
    const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
    const double vi0 = v[3 * i], vi1 = v[3 * i + 1], vi2 = v[3 * i + 2];
    const double wi0 = w[3 * i], wi1 = w[3 * i + 1], wi2 = w[3 * i + 2];
    const double ri = c.radius[i];
    // Frame: n = (x_j - x_i)/D (pair_frame in core/force_loop.cpp).
    const double br0 = x[3 * j] - xi0, br1 = x[3 * j + 1] - xi1, br2 = x[3 * j + 2] - xi2;
    const double distance = std::sqrt(br0 * br0 + br1 * br1 + br2 * br2);
    const double inverse_distance = 1.0 / distance;
    const double n0 = br0 * inverse_distance, n1 = br1 * inverse_distance, n2 = br2 * inverse_distance;
    const double rj = c.radius[j];
    const double vj0 = v[3 * j], vj1 = v[3 * j + 1], vj2 = v[3 * j + 2];
    const double wj0 = w[3 * j], wj1 = w[3 * j + 1], wj2 = w[3 * j + 2];
    const double dv0 = vj0 - vi0, dv1 = vj1 - vi1, dv2 = vj2 - vi2;
    // Positions one step back (leapfrog): the previous normal and distance.
    const double p0 = br0 - dv0 * step, p1 = br1 - dv1 * step, p2 = br2 - dv2 * step;
    const double distance_prev = std::sqrt(p0 * p0 + p1 * p1 + p2 * p2);
    const double inverse_prev = 1.0 / distance_prev;
    const double np0 = p0 * inverse_prev, np1 = p1 * inverse_prev, np2 = p2 * inverse_prev;
    const double twist = 0.5 * ((wi0 + wj0) * n0 + (wi1 + wj1) * n1 + (wi2 + wj2) * n2) * step;
    // Frame rotation phi = n_prev x n + twist n.
    const double f0 = (np1 * n2 - np2 * n1) + twist * n0;
    const double f1 = (np2 * n0 - np0 * n2) + twist * n1;
    const double f2 = (np0 * n1 - np1 * n0) + twist * n2;
    // The history vectors turned with the frame, their length kept.
    auto rotate = [&](double& a0, double& a1, double& a2) {
      const double magnitude2 = a0 * a0 + a1 * a1 + a2 * a2;
      const double t0 = a0 + (f1 * a2 - f2 * a1);
      const double t1 = a1 + (f2 * a0 - f0 * a2);
      const double t2 = a2 + (f0 * a1 - f1 * a0);
      const double turned2 = t0 * t0 + t1 * t1 + t2 * t2;
      const bool zero = magnitude2 == 0.0;
      const double scale = std::sqrt(magnitude2 / (zero ? 1.0 : turned2));
      a0 = zero ? a0 : t0 * scale;
      a1 = zero ? a1 : t1 * scale;
      a2 = zero ? a2 : t2 * scale;
    };
    double s0 = b.shear_before[0][l], s1 = b.shear_before[1][l], s2 = b.shear_before[2][l];
    rotate(s0, s1, s2);
    const double s_normal = s0 * n0 + s1 * n1 + s2 * n2;
    s0 -= s_normal * n0;
    s1 -= s_normal * n1;
    s2 -= s_normal * n2;
    double m0 = b.moment_before[0][l], m1 = b.moment_before[1][l], m2 = b.moment_before[2][l];
    rotate(m0, m1, m2);
    // Contact point: the middle of the overlap (or gap); levers a_i, a_j.
    const double lever_i = 0.5 * (distance + ri - rj);
    const double lever_j = 0.5 * (distance - ri + rj);
    // v_rel = (v_j - v_i) - (a_j w_j + a_i w_i) x n.
    const double a0 = lever_j * wj0 + lever_i * wi0, a1 = lever_j * wj1 + lever_i * wi1,
                 a2 = lever_j * wj2 + lever_i * wi2;
    const double vr0 = dv0 - (a1 * n2 - a2 * n1);
    const double vr1 = dv1 - (a2 * n0 - a0 * n2);
    const double vr2 = dv2 - (a0 * n1 - a1 * n0);
    const double vr_normal = vr0 * n0 + vr1 * n1 + vr2 * n2;
    const double ti0 = (vr0 - vr_normal * n0) * step, ti1 = (vr1 - vr_normal * n1) * step,
                 ti2 = (vr2 - vr_normal * n2) * step;
    const double ri0 = (wj0 - wi0) * step, ri1 = (wj1 - wi1) * step, ri2 = (wj2 - wi2) * step;

    b.normal[0][l] = n0, b.normal[1][l] = n1, b.normal[2][l] = n2;
    b.shear[0][l] = s0, b.shear[1][l] = s1, b.shear[2][l] = s2;
    b.moment[0][l] = m0, b.moment[1][l] = m1, b.moment[2][l] = m2;
    b.tangential_increment[0][l] = ti0, b.tangential_increment[1][l] = ti1, b.tangential_increment[2][l] = ti2;
    b.rotation_increment[0][l] = ri0, b.rotation_increment[1][l] = ri1, b.rotation_increment[2][l] = ri2;
    b.distance[l] = distance;
    b.distance_prev[l] = distance_prev;
    b.lever_i[l] = lever_i;
    b.lever_j[l] = lever_j;
    b.radius_i[l] = ri;
    b.radius_j[l] = rj;

    // A virgin elastic link: concrete_link_constants, concrete_normal_force and
    // concrete_shear_moment on AB/AE.
    const double opening = distance - b.d_init[l], opening_prev = distance_prev - b.d_init[l];
    const double mean_radius = 0.5 * (ri + rj);
    const double section = half_pi * (ri * ri + rj * rj);
    const double kn = m.young_pa * mean_radius;
    const double inverse_kn = 1.0 / kn;
    const double yield_force = m.sigma_c1_pa * section;
    // Bitwise & rather than &&: no branch in the loop.
    bool ok = b.lane[l] == kVirginLink;
    ok &= !(-opening > yield_force * inverse_kn * compression_bound);  // onto BC
    ok &= !(opening > m.tension_ratio * yield_force * inverse_kn);  // past w_t
    const double force = kn * (opening + 0.0);
    const double stored_before = 0.5 * kn * opening_prev * opening_prev;
    const double stored_after = 0.5 * kn * opening * opening;
    ok &= link_shear_moment(c, b, l, force, stored_before, stored_after, opening, opening_prev, kn, inverse_kn, section,
                            mean_radius, true);
    b.fast[l] = ok ? kVirginLink : kGeneralLane;
  }
  if (b.has_contact) {
    if (m.contact_moment) contact_lanes<true>(c, b);
    else contact_lanes<false>(c, b);
  }
  if (b.has_cracked) cracked_lanes(c, b, compression_bound);
  if (!b.has_rebar) return;

  // Rebar links (SPEC 3.6) that have never yielded, from the kinematics above.
  const SteelParams& steel = c.steel;
  const double sqrt3 = std::sqrt(3.0);
#pragma omp simd
  for (int l = 0; l < kLinkBatch; ++l) {
    const double ri = b.radius_i[l], rj = b.radius_j[l];
    // steel_link_constants
    const double mean_radius = 0.5 * (ri + rj);
    const double bar_radius = std::min(ri, rj);
    const double kn = steel.young_pa * mean_radius;
    const double ks = kn / (2.0 * (1.0 + kSteelPoisson));
    const double kr = 0.25 * kn * bar_radius * bar_radius;
    const double yield_force = steel.yield_pa * (kPi * bar_radius * bar_radius);
    const double hardening = kn * steel.hardening_ratio / (1.0 - steel.hardening_ratio);
    const double rupture_opening = steel.rupture_strain * b.d_init[l];
    const double shear_limit = yield_force / sqrt3;
    const double moment_limit = steel.yield_pa * 4.0 / 3.0 * bar_radius * bar_radius * bar_radius;
    // steel_normal_force with u_p = 0: elastic while |K_n u| <= F_y, below rupture.
    const double opening = b.distance[l] - b.d_init[l], opening_prev = b.distance_prev[l] - b.d_init[l];
    const double trial = kn * (opening - 0.0);
    const double relative = trial - hardening * 0.0;
    bool ok = b.lane[l] == kElasticRebar;
    ok &= !(opening > rupture_opening);
    ok &= std::abs(relative) - yield_force <= 0.0;
    // steel_shear_moment: both springs stay inside their limits, before and after.
    const double s0 = b.shear[0][l], s1 = b.shear[1][l], s2 = b.shear[2][l];
    const double m0 = b.moment[0][l], m1 = b.moment[1][l], m2 = b.moment[2][l];
    const double st0 = s0 + -ks * b.tangential_increment[0][l], st1 = s1 + -ks * b.tangential_increment[1][l],
                 st2 = s2 + -ks * b.tangential_increment[2][l];
    const double mt0 = m0 + -kr * b.rotation_increment[0][l], mt1 = m1 + -kr * b.rotation_increment[1][l],
                 mt2 = m2 + -kr * b.rotation_increment[2][l];
    const double shear_limit2 = shear_limit * shear_limit, moment_limit2 = moment_limit * moment_limit;
    ok &= s0 * s0 + s1 * s1 + s2 * s2 <= shear_limit2;
    ok &= st0 * st0 + st1 * st1 + st2 * st2 <= shear_limit2;
    ok &= m0 * m0 + m1 * m1 + m2 * m2 <= moment_limit2;
    ok &= mt0 * mt0 + mt1 * mt1 + mt2 * mt2 <= moment_limit2;
    // Energies as the general path: steel_stored_energy before and after, the
    // trapezoid work of the normal spring, the shear and rolling springs.
    const double force_prev_elastic = kn * (opening_prev - 0.0);
    const double stored_before = 0.5 * force_prev_elastic * force_prev_elastic / kn;
    const double stored_after = 0.5 * trial * trial / kn;
    const double normal_work = 0.5 * (b.normal_force_before[l] + trial) * (opening - opening_prev);
    const double normal_dissipated = normal_work - (stored_after - stored_before);
    const double inverse_ks = 1.0 / ks;
    const double inverse_kr = kr > 0.0 ? 1.0 / (kr > 0.0 ? kr : 1.0) : 0.0;
    const double stored = stored_after + 0.5 * (st0 * st0 + st1 * st1 + st2 * st2) * inverse_ks +
                          0.5 * (mt0 * mt0 + mt1 * mt1 + mt2 * mt2) * inverse_kr;
    // Forces and torques, as for the other lanes.
    set_forces(b, l, trial, st0, st1, st2, mt0, mt1, mt2, ok);
    b.plastic[l] = ok ? normal_dissipated + 0.0 : b.plastic[l];
    b.stored[l] = ok ? stored : b.stored[l];
    b.fast[l] = ok ? kElasticRebar : b.fast[l];
  }
}

}  // namespace demcrete
