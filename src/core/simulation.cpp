// The simulation's set-up and its step, the list of phases (SPEC 2); each phase
// in a file of its own: core/rebuild.cpp (the neighbour list), core/force_loop.cpp
// (interaction forces and the gather), core/body_contacts.cpp (walls and rigid
// bodies), core/integrate.cpp and core/rigid_bodies.cpp (integration),
// core/time_step.cpp (the stability estimate). Here too: the energies.
#include "core/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <vector>

#include "contact/neighbour_search.hpp"
#include "core/comm.hpp"
#include "core/parallel.hpp"
#include "laws/concrete_law.hpp"
#include "laws/interaction_step.hpp"
#include "laws/steel_law.hpp"

namespace demcrete {

std::size_t Simulation::force_block_size(std::size_t n) {
  // Small enough to balance the threads (16 to 32 blocks from 1,024 to 32,768 DEs),
  // large enough to amortise the per-block energy partial sums and to keep most
  // links inside a block (the gather takes the others).
  return std::clamp<std::size_t>(std::bit_ceil((n + 31) / 32), 64, kMaxForceBlock);
}

double EnergySnapshot::balance_error() const {
  const double now = kinetic + elastic + ledger.dissipated();
  const double work = ledger.boundary_work + ledger.gravity_work;
  const double scale = std::max({initial_total + std::fabs(work), now, 1e-300});
  return (now - work - initial_total) / scale;
}

double Simulation::contact_young(Index p, Index q) const {
  // SPEC 3.4: K_n = E * R_avg with the concrete's E; two steel DEs use the steel's.
  const bool both_steel = particles.material[p] == Material::Steel && particles.material[q] == Material::Steel;
  return both_steel ? params.steel.young_pa : params.concrete.young_pa;
}

double Simulation::contact_kn(Index p, Index q) const {
  return contact_young(p, q) * 0.5 * (particles.radius[p] + particles.radius[q]);
}

void Simulation::initialise() {
  const std::size_t n = particles.size();
  tan_friction_ = std::tan(deg_to_rad(params.concrete.friction_deg));
  // On several MPI ranks each rank builds the part of the model its share of the
  // DEs needs (docs/parallel.md): the links of which its DEs are `first`, then its
  // first list, then the shares weighed by their interactions, the ghosts fetched.
  start_shares(n);
  if (params.simulation.cohesive) create_cohesive_links();
  std::vector<unsigned long long> links = {interactions.size()};
  comm::sum_over_ranks(links);
  initial_links_ = links[0];

  double r_min = 1e300;
  for (double r : particles.radius) r_min = std::min(r_min, r);
  // Default skin 1.0 R_min: measured on the reference impact (docs/model.md).
  const double length = n > 0 ? r_min : 1.0;
  skin_ = params.simulation.skin_m > 0.0 ? params.simulation.skin_m : 1.0 * length;
  if (store_is_local_) interactions.build_adjacency(n, force_block_size(n));  // (the build keeps a share by it)
  rebuild_neighbours();
  assign_ranks();
  // The time step counts as contacts the pairs within 0.3 R_min of touching,
  // whatever the skin, so that the skin changes nothing in a run.
  dt_critical = estimate_critical_dt(0.3 * length);
  dt = params.simulation.dt_safety * dt_critical;

  // Leapfrog stores velocities at t - dt/2; the given initial velocities are
  // taken as those (first-order start, documented in docs/model.md).
  double kinetic = 0.0;
  for (std::size_t p = 0; p < n; ++p)
    kinetic += 0.5 * particles.mass[p] * particles.velocity[p].squaredNorm() +
               0.5 * particles.inertia(p) * particles.angular_velocity[p].squaredNorm();
  for (const RigidBody& b : bodies)
    kinetic += 0.5 * b.mass * b.velocity.squaredNorm() +
               0.5 * b.angular_velocity.dot((b.orientation * b.inertia_body.asDiagonal() *
                                             b.orientation.conjugate().toRotationMatrix()) * b.angular_velocity);
  kinetic_ = kinetic;
  elastic_ = compute_elastic_energy();
  initial_energy_ = kinetic + elastic_;
  initialised_ = true;
  release_freed_memory();  // the set-up's searches, the stores the shares replaced
}

void release_freed_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

void Simulation::create_cohesive_links() {
  // SPEC 3: every pair with D <= lambda (R_i + R_j) at t = 0 gets a cohesive
  // link, concrete-concrete and concrete-steel alike (concrete law). Steel-steel
  // pairs get a rebar link only between consecutive DEs of a bar (SPEC 3.6).
  interactions.clear();
  const ParticleStore& P = particles;
  // (On several ranks, the pairs whose `first` is in this rank's share.)
  const std::size_t lo = rank_begin(), hi = rank_end();
  std::vector<CandidatePair> pairs;
  if (ranks_current())
    find_pairs(P.position, P.radius, params.concrete.interaction_range, 0.0, pairs, lo, hi);
  else
    find_pairs(P.position, P.radius, params.concrete.interaction_range, 0.0, pairs);
  std::vector<CandidatePair> rebar;
  for (const CandidatePair& c : rebar_pairs)
    if (c.first >= lo && c.first < hi) rebar.push_back(c);
  if (rebar_pairs.empty()) {
    for (const CandidatePair& c : pairs) {
      if (P.material[c.first] != Material::Steel || P.material[c.second] != Material::Steel) continue;
      const double distance = (P.position[c.second] - P.position[c.first]).norm();
      if (std::fabs(distance - (P.radius[c.first] + P.radius[c.second])) <= 1e-6) rebar.push_back(c);
    }
  }
  std::sort(rebar.begin(), rebar.end(), [](const CandidatePair& a, const CandidatePair& b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
  });
  // Merge both sorted lists into the sorted store (reserved at once: no growth
  // by doubling, which would hold the arrays twice at the peak).
  interactions.reserve(pairs.size() + rebar.size());
  std::size_t r = 0;
  auto less = [](const CandidatePair& a, const CandidatePair& b) {
    return a.first != b.first ? a.first < b.first : a.second < b.second;
  };
  auto push_rebar = [&](const CandidatePair& c) {
    LinkHistory h;
    h.d_init = (P.position[c.second] - P.position[c.first]).norm();
    h.flags = kWasSteel;
    interactions.push(c.first, c.second, InteractionKind::SteelLink, h);
  };
  for (const CandidatePair& c : pairs) {
    while (r < rebar.size() && less(rebar[r], c)) push_rebar(rebar[r++]);
    if (r < rebar.size() && !less(c, rebar[r])) {
      push_rebar(rebar[r++]);
      continue;
    }
    if (P.material[c.first] == Material::Steel && P.material[c.second] == Material::Steel) continue;
    LinkHistory h;
    h.d_init = (P.position[c.second] - P.position[c.first]).norm();
    h.flags = kWasCohesive;
    interactions.push(c.first, c.second, InteractionKind::ConcreteLink, h);
  }
  while (r < rebar.size()) push_rebar(rebar[r++]);
}

void Simulation::step() {
  assert(initialised_);
  update_neighbours();  // core/rebuild.cpp: the list, or the wall and body contacts alone
  assign_ranks();        // core/decomposition.cpp: which DEs this rank steps (all on one rank)
  {
    ScopedPhase timer(timers, Phase::Forces);
    compute_interaction_forces();   // core/force_loop.cpp
    share_interaction_state();      // core/decomposition.cpp
    compute_body_contact_forces();  // core/body_contacts.cpp
    share_body_contacts();          // core/decomposition.cpp
    gather_forces();                // core/force_loop.cpp
    first_evaluation_ = false;
  }
  {
    ScopedPhase timer(timers, Phase::Integration);
    integrate();  // core/integrate.cpp, core/rigid_bodies.cpp
    share_kinematics();
  }
  time += dt;
  ++step_count;
}

double Simulation::compute_elastic_energy() const {
  // Contacts: (1/2) K_n g^2 + (1/2) |F_s|^2 / K_s, at the current positions.
  const InteractionStore& s = interactions;
  const ParticleStore& P = particles;
  const double ks_over_kn = params.concrete.ks_over_kn;
  // Links: the law's recoverable energy plus the shear and rolling springs.
  // Interaction k's term, 0 for a contact apart.
  const auto stored = [&](std::size_t k) -> double {
    const Index i = s.first[k], j = s.second[k];
    const double ri = P.radius[i], rj = P.radius[j];
    const double distance = (P.position[j] - P.position[i]).norm();
    const LinkHistory& h = s.history[k];
    switch (s.history[k].kind) {
      case InteractionKind::Contact: {
        const double reference = contact_reference(h, ri, rj);
        const double kn = contact_kn(i, j);
        const double ks = ks_over_kn * kn;
        const double shear_energy = ks > 0.0 ? 0.5 * s.shear_force[k].squaredNorm() / ks : 0.0;
        if (h.max_closure > 0.0) {  // a compacted contact (concrete.contact_hardening)
          const ConcreteLinkConstants c = concrete_link_constants(ri, rj, reference, params.concrete, tan_friction_);
          return concrete_contact_stored_energy(c, h, reference - distance) + shear_energy;
        }
        const double overlap = reference - distance;
        if (overlap <= 0.0) return 0.0;
        return 0.5 * kn * overlap * overlap + shear_energy;
      }
      case InteractionKind::ConcreteLink: {
        const ConcreteLinkConstants c = concrete_link_constants(ri, rj, h.d_init, params.concrete, tan_friction_);
        return concrete_stored_energy(c, h, distance - h.d_init) +
               shear_moment_stored_energy(s.shear_force[k], s.moment[k], c.shear_stiffness, c.rolling_stiffness);
      }
      case InteractionKind::SteelLink: {
        const SteelLinkConstants c = steel_link_constants(ri, rj, h.d_init, params.steel);
        return steel_stored_energy(c, h, distance - h.d_init) +
               shear_moment_stored_energy(s.shear_force[k], s.moment[k], c.shear_stiffness, c.rolling_stiffness);
      }
    }
    return 0.0;
  };
  // (Adding the +0 of a contact apart changes no bit of the sum.)
  double total = 0.0;
  if (!store_is_local_) {
    total = deterministic_sums<1>(s.size(), [&](std::size_t k, auto& acc) { acc[0] += stored(k); })[0];
  } else {
    total = sum_in_store_blocks(stored);
  }
  const std::size_t n_walls = walls.size();
  for (const BodyContact& bc : body_contacts) {
    const Index p = bc.particle;
    double distance;
    Vec3 normal;
    if (bc.body < n_walls)
      distance = walls[bc.body].distance(P.position[p]);
    else
      distance = bodies[bc.body - n_walls].signed_distance(P.position[p], normal);
    const double overlap = P.radius[p] - distance;
    if (overlap <= 0.0) continue;
    const double kn = params.concrete.young_pa * P.radius[p], ks = ks_over_kn * kn;
    total += 0.5 * kn * overlap * overlap + (ks > 0.0 ? 0.5 * bc.shear.squaredNorm() / ks : 0.0);
  }
  return total;
}

EnergySnapshot Simulation::energy_snapshot() const {
  EnergySnapshot e;
  e.kinetic = kinetic_;
  e.elastic = elastic_;
  e.initial_total = initial_energy_;
  e.ledger = energy;
  e.ledger.damping -= half_step_ahead_.damping;
  e.ledger.gravity_work -= half_step_ahead_.gravity_work;
  e.ledger.boundary_work -= half_step_ahead_.boundary_work;
  return e;
}

}  // namespace demcrete
