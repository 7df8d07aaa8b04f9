#include "core/integrate_kernel.hpp"

#include <cmath>

#include "core/particles.hpp"
#include "core/target_clones.hpp"

namespace demcrete {

DEMCRETE_TARGET_CLONES
void integrate_chunk(const IntegrateContext& c, std::size_t begin, int count, IntegrateTerms& terms) {
  const double step = c.step, alpha = c.alpha;
  const bool damped = alpha > 0.0;
  // (The pointers in locals: the stores below cannot then change them.)
  // (Offset to the chunk, so that DE q of the chunk is index q.)
  const double* const mass = c.mass + begin;
  const double* const radius = c.radius + begin;
  const std::uint8_t* const fixed = c.fixed + begin;
  const double* const force = c.force + 3 * begin;
  const double* const torque = c.torque + 3 * begin;
  double* const position = c.position + 3 * begin;
  double* const velocity = c.velocity + 3 * begin;
  double* const angular_velocity = c.angular_velocity + 3 * begin;
  const double gravity[3] = {c.gravity[0], c.gravity[1], c.gravity[2]};
  double* const kinetic = terms.kinetic;
  double* const damping = terms.damping;
  double* const gravity_work = terms.gravity;
  double* const boundary = terms.boundary;
  double* const speed2 = terms.speed2;
  // Cundall local damping of one DOF (SPEC 2): -alpha |F| sign(v_est), with
  // sign(x) as (x > 0) - (x < 0), 1, -1 or 0, without a branch; v_est is the
  // mid-step velocity estimate v + dt F / (2 m).
  auto damping_of = [&](double load, double speed, double inertia_of_dof) {
    const double estimate = speed + 0.5 * step * load / inertia_of_dof;
    const double sign = static_cast<double>(int(estimate > 0.0) - int(estimate < 0.0));
    return damped ? -alpha * std::fabs(load) * sign : 0.0;
  };
  auto dot = [](double a0, double a1, double a2, double b0, double b1, double b2) { return a0 * b0 + a1 * b1 + a2 * b2; };
  // (Scalars only, no local arrays: the vectoriser keeps them in registers.)
#pragma omp simd
  for (int q = 0; q < count; ++q) {
    const double m = mass[q], inertia = 0.4 * m * radius[q] * radius[q];
    const bool prescribed = fixed[q] == kFullyFixed, axial = fixed[q] == kAxialPrescribed;
    const double* const fq = force + 3 * q;
    const double* const tq = torque + 3 * q;
    const double f0 = fq[0] + m * gravity[0], f1 = fq[1] + m * gravity[1], f2 = fq[2] + m * gravity[2];
    const double t0 = tq[0], t1 = tq[1], t2 = tq[2];
    const double vo0 = velocity[3 * q], vo1 = velocity[3 * q + 1], vo2 = velocity[3 * q + 2];
    const double wo0 = angular_velocity[3 * q], wo1 = angular_velocity[3 * q + 1], wo2 = angular_velocity[3 * q + 2];
    const double df0 = damping_of(f0, vo0, m), df1 = damping_of(f1, vo1, m);
    const double df2 = axial ? 0.0 : damping_of(f2, vo2, m);  // z prescribed: no damping on it
    const double dq0 = damping_of(t0, wo0, inertia), dq1 = damping_of(t1, wo1, inertia),
                 dq2 = damping_of(t2, wo2, inertia);
    const double vn0 = vo0 + (f0 + df0) * (step / m), vn1 = vo1 + (f1 + df1) * (step / m);
    // z prescribed: the constraint cancels the z force and keeps the z velocity.
    const double vn2 = axial ? vo2 : vo2 + (f2 + df2) * (step / m);
    const double wn0 = wo0 + (t0 + dq0) * (step / inertia), wn1 = wo1 + (t1 + dq1) * (step / inertia),
                 wn2 = wo2 + (t2 + dq2) * (step / inertia);
    const double vm0 = 0.5 * (vo0 + vn0), vm1 = 0.5 * (vo1 + vn1), vm2 = 0.5 * (vo2 + vn2);
    const double wm0 = 0.5 * (wo0 + wn0), wm1 = 0.5 * (wo1 + wn1), wm2 = 0.5 * (wo2 + wn2);
    // Leapfrog: (1/2) m v(t - dt/2) . v(t + dt/2) is the kinetic energy at t
    // that the scheme conserves with the potential energy.
    const double kinetic_free =
        0.5 * m * dot(vo0, vo1, vo2, vn0, vn1, vn2) + 0.5 * inertia * dot(wo0, wo1, wo2, wn0, wn1, wn2);
    const double damping_term =
        (dot(df0, df1, df2, vm0, vm1, vm2) + dot(dq0, dq1, dq2, wm0, wm1, wm2)) * step;
    const double gravity_term = m * dot(gravity[0], gravity[1], gravity[2], vm0, vm1, vm2) * step;
    // z prescribed: the constraint's work on the system is minus the power of the z force.
    const double axial_work = f2 * vo2 * step;
    // Fully fixed (prescribed motion): the work the boundary does on the system is
    // minus the power of the forces the system exerts on it.
    const double boundary_fixed = (dot(fq[0], fq[1], fq[2], vo0, vo1, vo2) + dot(t0, t1, t2, wo0, wo1, wo2)) * step;
    const double kinetic_fixed =
        0.5 * m * dot(vo0, vo1, vo2, vo0, vo1, vo2) + 0.5 * inertia * dot(wo0, wo1, wo2, wo0, wo1, wo2);
    kinetic[q] = prescribed ? kinetic_fixed : kinetic_free;
    damping[q] = prescribed ? 0.0 : damping_term;
    gravity_work[q] = prescribed ? 0.0 : gravity_term;
    boundary[q] = prescribed ? boundary_fixed : axial ? axial_work : 0.0;
    const double v0 = prescribed ? vo0 : vn0, v1 = prescribed ? vo1 : vn1, v2 = prescribed ? vo2 : vn2;
    speed2[q] = dot(v0, v1, v2, v0, v1, v2);
    velocity[3 * q] = v0, velocity[3 * q + 1] = v1, velocity[3 * q + 2] = v2;
    angular_velocity[3 * q] = prescribed ? wo0 : wn0;
    angular_velocity[3 * q + 1] = prescribed ? wo1 : wn1;
    angular_velocity[3 * q + 2] = prescribed ? wo2 : wn2;
    position[3 * q] += v0 * step;
    position[3 * q + 1] += v1 * step;
    position[3 * q + 2] += v2 * step;
  }
}

}  // namespace demcrete
