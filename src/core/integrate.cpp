// Integration of the DEs (SPEC 2): leapfrog with Cundall damping, by blocks of
// DEs through the vectorised kernel (core/integrate_kernel.cpp), with the energy
// terms summed in DE order; then the walls and rigid bodies (core/rigid_bodies.cpp).
#include "core/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/comm.hpp"
#include "core/integrate_kernel.hpp"
#include "core/link_kernel.hpp"  // as_doubles
#include "core/parallel.hpp"

namespace demcrete {

void Simulation::integrate() {
  ParticleStore& P = particles;
  const double step = dt;
  const double alpha = params.simulation.damping;
  const Vec3 gravity = params.simulation.gravity;
  // Per block: kinetic energy, damping dissipation, gravity work, boundary work;
  // and the largest squared speed over the step, whose time integral bounds
  // every DE's displacement since the last neighbour build (no copy of the
  // positions at the build is kept: 24 bytes per DE, and a stream per step).
  struct Sums {
    double kinetic = 0.0;        // J, (1/2) m v(n-1/2).v(n+1/2)
    double damping = 0.0;        // J, dissipated (>= 0)
    double gravity_work = 0.0;   // J
    double boundary_work = 0.0;  // J, by the prescribed DEs
  };
  struct Partial {
    Sums acc;
    std::array<double, 4> damping_by_region{};
    double max_speed2 = 0.0;
  };
  const std::uint8_t* const region = damping_region.size() == P.size() ? damping_region.data() : nullptr;
  std::vector<Partial> partial(block_count(P.size()));
  // The per-DE arithmetic is a vectorised kernel (core/integrate_kernel.cpp);
  // each DE's energy terms go to a small buffer and are then summed here in DE
  // order, so every sum is the one of a scalar pass.
  IntegrateContext context;
  context.mass = P.mass.data();
  context.radius = P.radius.data();
  context.fixed = P.fixed.data();
  context.force = as_doubles(P.force.data());
  context.torque = as_doubles(P.torque.data());
  context.position = as_doubles(P.position.data());
  context.velocity = as_doubles(P.velocity.data());
  context.angular_velocity = as_doubles(P.angular_velocity.data());
  context.gravity[0] = gravity.x(), context.gravity[1] = gravity.y(), context.gravity[2] = gravity.z();
  context.step = step;
  context.alpha = alpha;
  // On several ranks, this rank's blocks (whole ones: core/decomposition.cpp).
  const std::size_t first_block = rank_begin() / kBlock, last_block = block_count(rank_end());
  for_blocks(P.size(), kBlock, first_block, last_block, [&](std::size_t begin, std::size_t end, std::size_t block) {
    Partial& part = partial[block];
    auto& acc = part.acc;
    IntegrateTerms terms;
    // The regions' sums in registers: each DE's term goes to its region's, +0 to
    // the others' (x - +0 is x, bit for bit), rather than to an array indexed by
    // the region, whose every update would wait for the last one's store.
    double region0 = 0.0, region1 = 0.0, region2 = 0.0, region3 = 0.0;
    for (std::size_t chunk = begin; chunk < end; chunk += kIntegrateChunk) {
      const int count = static_cast<int>(std::min(kIntegrateChunk, end - chunk));
      integrate_chunk(context, chunk, count, terms);
      // In DE order (adding a zero to a sum that starts at +0 changes no bit).
      for (int q = 0; q < count; ++q) {
        acc.kinetic += terms.kinetic[q];
        acc.damping -= terms.damping[q];
        if (region) {
          const unsigned r = region[chunk + q] & 3u;
          const double d = terms.damping[q];
          region0 -= r == 0 ? d : 0.0;
          region1 -= r == 1 ? d : 0.0;
          region2 -= r == 2 ? d : 0.0;
          region3 -= r == 3 ? d : 0.0;
        }
        acc.gravity_work += terms.gravity[q];
        acc.boundary_work -= terms.boundary[q];
        part.max_speed2 = std::max(part.max_speed2, terms.speed2[q]);
      }
    }
    part.damping_by_region = {region0, region1, region2, region3};
  });
  if (!rank_des_.empty()) {  // every rank's block sums, to be added in block order
    std::vector<std::size_t> pieces(rank_des_.size());
    for (std::size_t r = 0; r < pieces.size(); ++r) pieces[r] = block_count(rank_des_[r]);
    comm::share_pieces(partial, pieces);
  }
  Sums sums;
  double max_speed2 = 0.0;
  std::array<double, 4> damping_by_region{};
  for (const Partial& part : partial) {
    sums.kinetic += part.acc.kinetic;
    sums.damping += part.acc.damping;
    sums.gravity_work += part.acc.gravity_work;
    sums.boundary_work += part.acc.boundary_work;
    for (int a = 0; a < 4; ++a) damping_by_region[a] += part.damping_by_region[a];
    max_speed2 = std::max(max_speed2, part.max_speed2);
  }
  double kinetic = sums.kinetic;
  const EnergyLedger before = energy;
  energy.damping += sums.damping;
  for (int a = 0; a < 4; ++a) energy.damping_by_region[a] += region ? damping_by_region[a] : a == 0 ? sums.damping : 0.0;
  energy.gravity_work += sums.gravity_work;
  energy.boundary_work += sums.boundary_work;
  // |x(t) - x(build)| <= sum over the steps of |v| dt <= sum of max |v| dt: a bound,
  // so the list may be rebuilt a little earlier than needed, never later. The
  // forces do not depend on when it is rebuilt (a pair leaves or joins the list
  // only while it is apart, without force or history).
  const double largest_displacement = std::sqrt(max_speed2) * step;
  max_displacement_ += largest_displacement;
  max_displacement_bodies_ += largest_displacement;

  integrate_walls_and_bodies(kinetic);  // core/rigid_bodies.cpp
  kinetic_ = kinetic;
  // These works are those of the step's forces over [t - dt/2, t + dt/2]: half of
  // it lies past the instant t at which the kinetic and elastic energies are taken.
  half_step_ahead_.damping = 0.5 * (energy.damping - before.damping);
  half_step_ahead_.gravity_work = 0.5 * (energy.gravity_work - before.gravity_work);
  half_step_ahead_.boundary_work = 0.5 * (energy.boundary_work - before.boundary_work);
}

}  // namespace demcrete
