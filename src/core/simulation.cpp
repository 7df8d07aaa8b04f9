#include "core/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "core/integrate_kernel.hpp"
#include "core/link_kernel.hpp"
#include "core/parallel.hpp"
#include "laws/concrete_law.hpp"
#include "laws/contact_law.hpp"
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
  if (params.simulation.cohesive) create_cohesive_links();
  initial_links_ = interactions.size();

  double r_min = 1e300;
  for (double r : particles.radius) r_min = std::min(r_min, r);
  // Default skin 1.0 R_min: measured on the reference impact (docs/model.md).
  const double length = n > 0 ? r_min : 1.0;
  skin_ = params.simulation.skin_m > 0.0 ? params.simulation.skin_m : 1.0 * length;
  rebuild_neighbours();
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
}

void Simulation::create_cohesive_links() {
  // SPEC 3: every pair with D <= lambda (R_i + R_j) at t = 0 gets a cohesive
  // link, concrete-concrete and concrete-steel alike (concrete law). Steel-steel
  // pairs get a rebar link only between consecutive DEs of a bar (SPEC 3.6).
  interactions.clear();
  const ParticleStore& P = particles;
  std::vector<CandidatePair> pairs;
  find_pairs(P.position, P.radius, params.concrete.interaction_range, 0.0, pairs);
  std::vector<CandidatePair> rebar = rebar_pairs;
  if (rebar.empty()) {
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

bool Simulation::needs_rebuild() const {
  // Two DEs approach each other by at most twice the largest displacement.
  return rebuild_requested_ || 2.0 * max_displacement_ > skin_;
}

bool Simulation::needs_body_rebuild() const {
  // A wall or body moving needs only its own contact list rebuilt (an impact's
  // missile moves its skin in a few steps; the DE pairs keep theirs much longer).
  for (std::size_t w = 0; w < walls.size(); ++w)
    if ((walls[w].point - wall_point_at_build_[w]).norm() + max_displacement_bodies_ > skin_) return true;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double moved = (bodies[b].position - body_position_at_build_[b]).norm() +
                         body_rotation_since_build_[b] * bodies[b].extent();
    if (moved + max_displacement_bodies_ > skin_) return true;
  }
  return false;
}

void Simulation::mark_body_build() {
  body_position_at_build_.resize(bodies.size());
  body_rotation_since_build_.assign(bodies.size(), 0.0);
  for (std::size_t b = 0; b < bodies.size(); ++b) body_position_at_build_[b] = bodies[b].position;
  wall_point_at_build_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_point_at_build_[w] = walls[w].point;
  max_displacement_bodies_ = 0.0;
}

void Simulation::rebuild_neighbours() {
  ScopedPhase timer(timers, Phase::Neighbour);
  ++rebuild_count;
  // DEs moved from outside the step: no interaction is known to be at rest.
  const bool moved_from_outside = rebuild_requested_;
  rebuild_requested_ = false;
  find_pairs(particles.position, particles.radius, 1.0, skin_, pair_buffer_);

  // Merge the sorted candidate pairs with the sorted store: links (intact or
  // broken) and compacted contacts are kept for good; contacts are kept, with their shear history,
  // while their pair is still a candidate; new candidates start as contacts.
  // In place, so that the store is never held twice (the peak memory of a run):
  // (1) one forward walk compacts the kept interactions to the front of the
  // store and the new candidates to the front of the candidate buffer (both stay
  // sorted, their keys are disjoint); (2) each array grows to its exact final
  // size, one at a time, and a backward merge interleaves the two.
  InteractionStore& s = interactions;
  auto key_store = [&](std::size_t k) { return (std::uint64_t(s.first[k]) << 32) | s.second[k]; };
  auto key_pair = [&](std::size_t c) {
    return (std::uint64_t(pair_buffer_[c].first) << 32) | pair_buffer_[c].second;
  };
  // A contact that has compacted keeps its history too (its plastic closure),
  // so that the forces never depend on when the list is rebuilt.
  auto persistent = [&](std::size_t k) {
    const LinkHistory& h = s.history[k];
    return h.kind != InteractionKind::Contact || (h.flags & (kWasCohesive | kWasSteel)) || h.max_closure > 0.0;
  };
  std::size_t kept = 0, added = 0;
  auto keep = [&](std::size_t k) {  // kept <= k: a forward copy is safe
    s.first[kept] = s.first[k];
    s.second[kept] = s.second[k];
    s.history[kept] = s.history[k];
    if (moved_from_outside) s.history[kept].flags &= static_cast<std::uint8_t>(~kFrozenAtRest);
    s.shear_force[kept] = s.shear_force[k];
    s.moment[kept] = s.moment[k];
    s.normal_force[kept] = s.normal_force[k];
    ++kept;
  };
  {
    std::size_t a = 0, c = 0;
    const std::size_t n_old = s.size(), n_pairs = pair_buffer_.size();
    while (a < n_old || c < n_pairs) {
      if (c == n_pairs || (a < n_old && key_store(a) < key_pair(c))) {
        if (persistent(a)) keep(a);
        ++a;
      } else if (a == n_old || key_pair(c) < key_store(a)) {
        pair_buffer_[added++] = pair_buffer_[c];  // added <= c
        ++c;
      } else {
        keep(a);  // a contact whose pair is still a candidate, or a link
        ++a;
        ++c;
      }
    }
  }
  const std::size_t total = kept + added;
  // Backward merge of store[0, kept) and the new pairs [0, added) into [0, total),
  // one array at a time: `from_store` says, for each output slot from the end,
  // whether it takes the next store entry (true) or the next new pair.
  std::vector<bool> from_store(total);
  {
    std::size_t a = kept, c = added;
    for (std::size_t out = total; out-- > 0;) {
      from_store[out] = c == 0 || (a > 0 && key_store(a - 1) > key_pair(c - 1));
      if (from_store[out]) --a; else --c;
    }
  }
  auto merge_array = [&](auto& v, auto&& value_of_pair) {
    v.reserve(total);  // exact: no growth slack
    v.resize(std::max(v.size(), total));
    std::size_t a = kept, c = added;
    for (std::size_t out = total; out-- > 0;) {
      if (from_store[out]) v[out] = v[--a];
      else v[out] = value_of_pair(--c);
    }
    v.resize(total);
  };
  merge_array(s.first, [&](std::size_t c) { return pair_buffer_[c].first; });
  merge_array(s.second, [&](std::size_t c) { return pair_buffer_[c].second; });
  merge_array(s.history, [](std::size_t) { return LinkHistory{}; });
  merge_array(s.shear_force, [](std::size_t) { return Vec3(Vec3::Zero()); });
  merge_array(s.moment, [](std::size_t) { return Vec3(Vec3::Zero()); });
  merge_array(s.normal_force, [](std::size_t) { return 0.0; });
  interactions.build_adjacency(particles.size(), force_block_size(particles.size()));
  apart_wake_.assign(total, 0);  // the displacements restart from 0

  rebuild_body_contacts();
  // The candidate buffer is not kept between builds (8 bytes per pair: it
  // would add about 70 bytes per DE to the resident memory for nothing).
  std::vector<CandidatePair>().swap(pair_buffer_);
  mark_body_build();
  max_displacement_ = 0.0;
}

void Simulation::rebuild_body_contacts() {
  // Candidates: DEs within their radius plus the skin of a wall or body; the
  // shear history of contacts that persist is carried over.
  std::vector<BodyContact> next;
  const std::size_t n = particles.size();
  const Index n_walls = static_cast<Index>(walls.size());
  auto carry = [&](Index body, Index p) {
    BodyContact bc;
    bc.body = body;
    bc.particle = p;
    auto it = std::lower_bound(body_contacts.begin(), body_contacts.end(), bc, [](const BodyContact& x, const BodyContact& y) {
      return x.body != y.body ? x.body < y.body : x.particle < y.particle;
    });
    if (it != body_contacts.end() && it->body == body && it->particle == p) {
      bc.shear = it->shear;
      bc.max_closure = it->max_closure;
      bc.state = it->state;
      bc.normal_force = it->normal_force;
      bc.overlap = it->overlap;
    }
    next.push_back(bc);
  };
  for (Index w = 0; w < n_walls; ++w)
    for (std::size_t p = 0; p < n; ++p)
      if (walls[w].distance(particles.position[p]) < particles.radius[p] + skin_) carry(w, static_cast<Index>(p));
  for (Index b = 0; b < bodies.size(); ++b)
    for (std::size_t p = 0; p < n; ++p) {
      Vec3 normal;
      if (bodies[b].signed_distance(particles.position[p], normal) < particles.radius[p] + skin_)
        carry(n_walls + b, static_cast<Index>(p));
    }
  body_contacts = std::move(next);
}

void Simulation::step() {
  assert(initialised_);
  if (needs_rebuild()) {
    rebuild_neighbours();
  } else if (needs_body_rebuild()) {
    ScopedPhase timer(timers, Phase::Neighbour);
    ++body_rebuild_count;
    rebuild_body_contacts();
    mark_body_build();
  }
  {
    ScopedPhase timer(timers, Phase::Forces);
    compute_interaction_forces();
    compute_body_contact_forces();
    gather_forces();
    first_evaluation_ = false;
  }
  {
    ScopedPhase timer(timers, Phase::Integration);
    integrate();
  }
  time += dt;
  ++step_count;
}


double Simulation::plastic_closure_of(std::size_t k) const {
  const Index i = interactions.first[k], j = interactions.second[k];
  return interaction_plastic_closure(concrete_material(params.concrete, tan_friction_), interactions.history[k],
                                     particles.radius[i], particles.radius[j]);
}

namespace {

// What the general path of the force loop takes from the kernel's batch, per interaction.
struct PairKinematics {
  Vec3 normal;                // n, from i to j
  Vec3 shear;                 // the stored shear turned with the frame, in the tangent plane
  Vec3 moment;                // the stored moment turned with the frame
  Vec3 tangential_increment;  // m, du_s of j relative to i at the contact point
  Vec3 rotation_increment;    // rad, (w_j - w_i) dt
  double distance, distance_prev, lever_i, radius_j;
};

// Whether fast lane l of the batch gave exact zeros: no force, shear, moment,
// stored or dissipated energy (what the caller takes of each kind of fast lane).
inline bool batch_lane_is_zero(const LinkBatch& b, int l) {
  if (b.fast[l] == kSeparatedContact) return b.friction[l] == 0.0;  // its state is set to zero
  bool zero = b.normal_force_after[l] == 0.0 && b.stored[l] == 0.0 &&
              (b.fast[l] == kSimpleContact ? b.friction[l] : b.plastic[l]) == 0.0;
  for (int a = 0; a < 3; ++a) zero = zero && b.shear_after[a][l] == 0.0 && b.moment_after[a][l] == 0.0;
  return zero;
}

// For the contact staged in lane l: its gap D - touch >= 0 if it is apart and at
// rest, with no stored shear, moment or normal force (all +0, as a separated
// contact leaves them) and its centres at least `touch` apart, with the
// kernel's arithmetic for the distance; -1 otherwise. Its kernel lane would give
// kSeparatedContact with every term +0 (no shear to release), so the force loop
// leaves it out: adding +0 to a sum that starts at +0 changes no bit. (D - touch
// >= 0 exactly when D >= touch.)
inline double contact_apart_at_rest_gap(const LinkBatch& b, int l, const double* x) {
  const auto bits = [](double a) { return std::bit_cast<std::uint64_t>(a); };
  std::uint64_t any = bits(b.normal_force_before[l]);
  for (int a = 0; a < 3; ++a) any |= bits(b.shear_before[a][l]) | bits(b.moment_before[a][l]);
  const Index i = b.first[l], j = b.second[l];
  const double br0 = x[3 * j] - x[3 * i], br1 = x[3 * j + 1] - x[3 * i + 1], br2 = x[3 * j + 2] - x[3 * i + 2];
  const double gap = std::sqrt(br0 * br0 + br1 * br1 + br2 * br2) - b.touch[l];
  return any == 0 && gap >= 0.0 ? gap : -1.0;
}

// The wake level (Simulation::apart_wake_) of a contact apart at rest with gap
// `gap` while the largest displacement since the build is `displacement`: until
// that bound reaches displacement + gap/2, each DE moves at most gap/2 more, so
// the centres cannot close in by the gap. Rounded down, less a margin of 1e-9 of
// the zero-force distance and one unit for the round-off of the distances, of the
// displacement bound and of the division; 0 (not asleep) when nothing is left.
// The highest level, which is also the number of units in skin/2.
inline constexpr std::uint8_t kWakeTop = std::numeric_limits<std::uint8_t>::max();

inline std::uint8_t apart_wake_level(double gap, double touch, double displacement, double unit) {
  const double units = (displacement + 0.5 * gap - 1e-9 * touch) / unit - 1.0;
  return units >= kWakeTop ? kWakeTop : units >= 1.0 ? static_cast<std::uint8_t>(units) : std::uint8_t{0};
}

inline PairKinematics batch_kinematics(const LinkBatch& b, Index l) {
  auto vec = [l](const double (&a)[3][kLinkBatch]) { return Vec3(a[0][l], a[1][l], a[2][l]); };
  return {vec(b.normal), vec(b.shear), vec(b.moment), vec(b.tangential_increment), vec(b.rotation_increment),
          b.distance[l], b.distance_prev[l], b.lever_i[l], b.radius_j[l]};
}

// Unit normal from DE i to DE j and their centre distance. The force loop and
// the gather of the `second` DEs both call this on the same positions, so they
// get the same bits and the pair's forces cancel exactly (momentum).
struct PairFrame {
  Vec3 branch;    // x_j - x_i
  Vec3 normal;    // branch / distance
  double distance;
};

inline PairFrame pair_frame(const Vec3& xi, const Vec3& xj) {
  PairFrame f;
  f.branch = xj - xi;
  f.distance = f.branch.norm();
  f.normal = f.branch * (1.0 / f.distance);
  return f;
}

}  // namespace

void Simulation::compute_interaction_forces() {
  InteractionStore& s = interactions;
  ParticleStore& P = particles;
  // Increments since the last evaluation; none at the first one (t = 0 is the
  // reference state: links are at rest, contacts start without shear).
  const double step = first_evaluation_ ? 0.0 : dt;
  const InteractionLaw law = interaction_law(params.concrete, params.steel, tan_friction_);
  // The loop runs over fixed blocks of DEs and, for each DE, over the
  // interactions of which it is `first` (contiguous in the sorted store): the DE's
  // force and torque from those are summed in a register and written once. Per
  // block: friction, plastic and rupture dissipation, and the elastic energy
  // stored at this step's positions (deterministic sums).
  const std::size_t n = P.size();
  LinkKernelContext kernel;
  kernel.position = as_doubles(P.position.data());
  kernel.velocity = as_doubles(P.velocity.data());
  kernel.angular_velocity = as_doubles(P.angular_velocity.data());
  kernel.radius = P.radius.data();
  kernel.step = step;
  kernel.concrete = law.concrete;
  kernel.inverse_ks_over_kn = law.inverse_ks_over_kn;
  kernel.inverse_beta = law.inverse_beta;
  kernel.steel = params.steel;
  // The apart contacts still asleep: those whose wake level is above this one,
  // in units of (skin/2)/255 (the list is rebuilt before the bound passes skin/2).
  if (apart_wake_.size() != s.size()) apart_wake_.assign(s.size(), 0);  // a store changed from outside
  std::uint8_t* const apart_wake = apart_wake_.data();
  const double wake_unit = 0.5 * skin_ / kWakeTop;
  const double wake_level = wake_unit > 0.0 ? max_displacement_ / wake_unit : 1e300;
  const std::size_t force_block = force_block_size(n);
  std::vector<InteractionEnergy> partial(block_count(n, force_block));
  // Threads take runs of blocks of about equal time at the last step (at the
  // first, of equal interaction counts).
  for_blocks_timed(n, force_block, s.first_offset, force_block_seconds_,
                   [&](std::size_t begin, std::size_t end, std::size_t block) {
    InteractionEnergy terms;  // the block's sums
    // Each DE's sum over the interactions of which it is `first`, and over those of
    // which it is `second` whose `first` is in the block too; gather_forces adds
    // the rest. With the DEs in a spatial order most links stay within a block,
    // and the gather need not recompute their frame.
    std::array<Vec3, kMaxForceBlock> block_force, block_torque;
    for (std::size_t q = 0; q < end - begin; ++q) {
      block_force[q].setZero();
      block_torque[q].setZero();
    }
    // The block's interactions, in store order (by first DE, then second), in
    // batches: the vectorised kernel (core/link_kernel.cpp) computes the
    // kinematics of every interaction of the batch, and the whole step of the
    // virgin elastic links, of the elastic rebar links and of the frictional
    // contacts; the general path below takes the other links. Every sum
    // is then taken in increasing interaction order, as in one scalar pass: a
    // DE's sum gets its `second` terms from the DEs before it in the block, then
    // its own `first` terms.
    //
    // The interactions between two frozen DEs (fully fixed, at rest: a slab's
    // clamped border) whose last step gave exact zeros are skipped: their terms
    // are +0 or -0, and adding a zero to a sum that starts at +0 changes no bit.
    LinkBatch batch;
    for (int l = 0; l < kLinkBatch; ++l) {  // finite from the start
      batch.touch[l] = 1.0;
      batch.contact_young[l] = 0.0;
    }
    const Index k_stop = s.first_offset[end];
    Index k_next = s.first_offset[begin];
    while (k_next < k_stop) {
      // Each interaction is staged into lane `count`, which advances only when it
      // is kept. The lane is filled whatever the kind, whose mix is unpredictable,
      // without a branch on it; only what a contact alone needs (its zero-force
      // distance, E and distance test) is behind one (in every lane the test made
      // the loop slower: docs/performance.md).
      int count = 0;
      bool has_rebar = false, has_contact = false;
      for (; k_next < k_stop && count < kLinkBatch; ++k_next) {
        const Index k = k_next;
        if (apart_wake[k] > wake_level) continue;  // apart at rest, and still apart
        LinkHistory& h = s.history[k];
        const Index i = s.first[k], j = s.second[k];
        if (h.flags & kFrozenAtRest) {
          if (is_frozen(i) && is_frozen(j)) continue;
          h.flags &= static_cast<std::uint8_t>(~kFrozenAtRest);  // set going again
        }
        const int l = count;
        batch.index[l] = k;
        batch.first[l] = i;
        batch.second[l] = j;
        batch.d_init[l] = h.d_init;
        for (int a = 0; a < 3; ++a) {
          batch.shear_before[a][l] = s.shear_force[k][a];
          batch.moment_before[a][l] = s.moment[k][a];
        }
        batch.normal_force_before[l] = s.normal_force[k];
        const bool elastic = h.state == LinkState::Elastic;
        const bool virgin = (h.kind == InteractionKind::ConcreteLink) & elastic & (h.max_closure == 0.0) &
                            (h.max_opening == 0.0);
        const bool rebar = (h.kind == InteractionKind::SteelLink) & elastic & (h.max_closure == 0.0);
        const bool contact = h.kind == InteractionKind::Contact;
        // A contact that has compacted (concrete.contact_hardening) takes the general path.
        const bool simple_contact = contact & (h.max_closure == 0.0);
        batch.lane[l] = virgin ? kVirginLink : rebar ? kElasticRebar : simple_contact ? kSimpleContact : kGeneralLane;
        // A contact's zero-force distance and E, under the branch on the kind that
        // the distance test needs anyway (a link lane keeps earlier, finite values,
        // which only the contact law's discarded results see).
        double gap = -1.0;
        if (contact) {
          // Its zero-force distance: the reference one, less its own plastic closure.
          const double reference = contact_reference(h, P.radius[i], P.radius[j]);
          batch.touch[l] = simple_contact ? reference : reference - plastic_closure_of(k);
          batch.contact_young[l] = contact_young(i, j);
          gap = contact_apart_at_rest_gap(batch, l, kernel.position);
        }
        const bool left_out = gap >= 0.0;
        if (left_out) apart_wake[k] = apart_wake_level(gap, batch.touch[l], max_displacement_, wake_unit);
        count += !left_out;
        has_rebar |= rebar;
        has_contact |= contact & !left_out;
      }
      if (count == 0) break;
      batch.count = count;
      batch.has_rebar = has_rebar;
      batch.has_contact = has_contact;
      // Lanes past the end repeat the batch's first interaction, as inactive lanes.
      for (int l = count; l < kLinkBatch; ++l) {
        batch.first[l] = batch.first[0];
        batch.second[l] = batch.second[0];
        batch.d_init[l] = batch.d_init[0];
        for (int a = 0; a < 3; ++a) {
          batch.shear_before[a][l] = batch.shear_before[a][0];
          batch.moment_before[a][l] = batch.moment_before[a][0];
        }
        batch.normal_force_before[l] = batch.normal_force_before[0];
        batch.touch[l] = batch.touch[0];
        batch.contact_young[l] = batch.contact_young[0];
        batch.lane[l] = kGeneralLane;
      }
      link_batch_kernel(kernel, batch);
      for (int l = 0; l < count; ++l) {
        const Index k = batch.index[l];
        const Index i = s.first[k], j = s.second[k];
        Vec3& force_on_first = block_force[i - begin];
        Vec3& torque_on_first = block_torque[i - begin];
        const std::int32_t fast = batch.fast[l];
        // A fast lane between frozen DEs that gave exact zeros is skipped from now
        // on (the general lanes are not: links with a history, rare there).
        if (fast != kGeneralLane && is_frozen(i) && is_frozen(j) && batch_lane_is_zero(batch, l))
          s.history[k].flags |= kFrozenAtRest;
        if (fast == kSeparatedContact) {
          // As the general path's separated contact below: the shear slips away.
          terms.friction += batch.friction[l];
          s.shear_force[k].setZero();
          s.moment[k].setZero();
          s.normal_force[k] = 0.0;
          continue;
        }
        if (fast != kGeneralLane) {
          const Vec3 f(batch.force_on_second[0][l], batch.force_on_second[1][l], batch.force_on_second[2][l]);
          const double normal_force = batch.normal_force_after[l];
          s.shear_force[k] = Vec3(batch.shear_after[0][l], batch.shear_after[1][l], batch.shear_after[2][l]);
          s.moment[k] = Vec3(batch.moment_after[0][l], batch.moment_after[1][l], batch.moment_after[2][l]);
          s.normal_force[k] = normal_force;
          // (A rebar link's sliding term, exactly 0, is left out: adding +0 changes no bit.)
          if (fast == kSimpleContact) terms.friction += batch.friction[l];
          else terms.plastic += batch.plastic[l];
          terms.stored += batch.stored[l];
          force_on_first -= f;
          torque_on_first += Vec3(batch.torque_on_first[0][l], batch.torque_on_first[1][l], batch.torque_on_first[2][l]);
          // (A contact without force gives j nothing, as in the general path.)
          if (j < end && !(fast == kSimpleContact && normal_force == 0.0)) {
            block_force[j - begin] += f;
            block_torque[j - begin] +=
                Vec3(batch.torque_on_second[0][l], batch.torque_on_second[1][l], batch.torque_on_second[2][l]);
          }
          continue;
        }
        // The general path: the whole step of the interaction (laws/interaction_step.hpp).
        const PairKinematics q = batch_kinematics(batch, l);
        InteractionKinematics kinematics;
        kinematics.distance = q.distance;
        kinematics.distance_prev = q.distance_prev;
        kinematics.tangential_increment = q.tangential_increment;
        kinematics.rotation_increment = q.rotation_increment;
        kinematics.radius_i = batch.radius_i[l];
        kinematics.radius_j = q.radius_j;
        kinematics.contact_young = contact_young(i, j);
        Vec3& shear = s.shear_force[k];
        Vec3& moment = s.moment[k];
        shear = q.shear;
        moment = q.moment;
        if (!interaction_step(law, kinematics, s.history[k], shear, moment, s.normal_force[k], terms)) continue;
        const double normal_force = s.normal_force[k];
        const Vec3& normal = q.normal;
        // Force on j: f = -F n + F_s; on i: -f. Torques: arm x force with the arms
        // along n, so only the shear turns (n x n = 0 is dropped): on i
        // -a_i (n x F_s) - M, on j -a_j (n x F_s) + M (gather_forces).
        force_on_first -= -normal_force * normal + shear;
        torque_on_first -= q.lever_i * normal.cross(shear) + moment;
        // The same terms on j, when j is in this block and the gather would add
        // them (it skips contacts without force): the same bits as it would.
        if (j < end && !(normal_force == 0.0 && s.history[k].kind == InteractionKind::Contact)) {
          const double lever_j = 0.5 * (q.distance - kinematics.radius_i + kinematics.radius_j);
          block_force[j - begin] += -normal_force * normal + shear;
          block_torque[j - begin] += moment - lever_j * normal.cross(shear);
        }
      }
    }
    for (std::size_t p = begin; p < end; ++p) {
      P.force[p] = block_force[p - begin];
      P.torque[p] = block_torque[p - begin];
    }
    partial[block] = terms;
  });
  elastic_ = 0.0;
  for (const InteractionEnergy& p : partial) {
    energy.friction += p.friction;
    energy.plastic += p.plastic;
    energy.rupture += p.rupture;
    elastic_ += p.stored;
  }
}

void Simulation::compute_body_contact_forces() {
  const ParticleStore& P = particles;
  const ConcreteMaterial concrete = concrete_material(params.concrete, tan_friction_);
  const std::size_t n_walls = walls.size();
  const double ks_over_kn = params.concrete.ks_over_kn;
  const double step = first_evaluation_ ? 0.0 : dt;
  const long n = static_cast<long>(body_contacts.size());
#pragma omp parallel for schedule(static)
  for (long c = 0; c < n; ++c) {
    BodyContact& bc = body_contacts[c];
    const Index p = bc.particle;
    const double radius = P.radius[p];
    double distance;
    Vec3 normal;  // from the body to the DE
    Vec3 body_velocity_at_point;
    double tan_friction;
    Vec3 contact_point;
    if (bc.body < n_walls) {
      const Wall& w = walls[bc.body];
      distance = w.distance(P.position[p]);
      normal = w.normal;
      contact_point = P.position[p] - normal * distance;
      body_velocity_at_point = w.velocity;
      tan_friction = w.tan_friction;
    } else {
      const RigidBody& b = bodies[bc.body - n_walls];
      distance = b.signed_distance(P.position[p], normal);
      contact_point = P.position[p] - normal * distance;
      body_velocity_at_point = b.velocity + b.angular_velocity.cross(contact_point - b.position);
      tan_friction = b.tan_friction;
    }
    const double overlap = radius - distance;
    const double overlap_prev = bc.overlap, force_prev = bc.normal_force;
    bc.overlap = overlap;
    bc.dissipated = 0.0;
    bc.plastic = 0.0;
    bc.stored = 0.0;
    // SPEC 3.7: K_n = E * R of the DE, E of concrete.
    const double kn = params.concrete.young_pa * radius;
    // With missile.contact_hardening, a concrete DE against the missile compacts
    // on the concrete's envelope, as against a steel DE of its own size: R_avg = R,
    // S_int = pi R^2, D_init = 2 R (K_n = E R as above).
    const bool hardening = bc.body >= n_walls && params.missile.contact_hardening &&
                           P.material[p] == Material::Concrete && params.concrete.law == ConcreteLaw::Hardening;
    double normal_force = overlap > 0.0 ? -kn * overlap : 0.0;
    if (hardening) {
      const ConcreteLinkConstants c = concrete_link_constants(radius, radius, 2.0 * radius, concrete);
      LinkHistory h;
      h.max_closure = bc.max_closure;
      h.state = bc.state;
      const LinkHistory before = h;
      const double stored_before = concrete_contact_stored_energy(c, before, overlap_prev);
      normal_force = concrete_contact_force(c, h, overlap);
      bc.stored = concrete_contact_stored_energy(c, h, overlap);
      bc.plastic = 0.5 * (force_prev + normal_force) * (overlap_prev - overlap) - (bc.stored - stored_before);
      bc.max_closure = h.max_closure;
      bc.state = h.state;
    }
    if (normal_force == 0.0) {
      // Separated: the shear spring slips away (friction, as for DE contacts).
      if (ks_over_kn > 0.0) bc.dissipated = 0.5 * bc.shear.squaredNorm() / (ks_over_kn * kn);
      bc.shear.setZero();
      bc.normal_force = 0.0;
      bc.force_on_particle.setZero();
      bc.torque_on_particle.setZero();
      continue;
    }
    // The normal may turn (missile edges): keep the shear in the tangent plane, same length.
    const double magnitude = bc.shear.norm();
    bc.shear -= bc.shear.dot(normal) * normal;
    const double projected = bc.shear.norm();
    if (projected > 0.0) bc.shear *= magnitude / projected;
    const Vec3 arm = -normal * (radius - 0.5 * overlap);
    const Vec3 v_rel = (P.velocity[p] + P.angular_velocity[p].cross(arm)) - body_velocity_at_point;
    const Vec3 tangential_increment = (v_rel - v_rel.dot(normal) * normal) * step;
    bc.dissipated = coulomb_shear(normal_force, bc.shear, tangential_increment, ks_over_kn * kn, tan_friction);
    bc.normal_force = normal_force;
    if (!hardening) bc.stored = 0.5 * kn * overlap * overlap;
    if (ks_over_kn > 0.0) bc.stored += 0.5 * bc.shear.squaredNorm() / (ks_over_kn * kn);
    bc.contact_point = contact_point;
    bc.force_on_particle = -normal_force * normal + bc.shear;
    bc.torque_on_particle = arm.cross(bc.force_on_particle);
  }
}

void Simulation::gather_forces() {
  // The force loop has written each DE's sum over the interactions of which it
  // is `first`, and of those of which it is `second` whose `first` is in the same
  // block; each DE now adds the other ones of which it is `second`, in increasing
  // interaction order, from the updated persistent state: f = -F n + F_s and
  // -a_j (n x F_s) + M, with n and a_j from the same positions (no per-step
  // result is stored per interaction). Fixed order per DE: bit-identical sums
  // whatever the thread count.
  const InteractionStore& s = interactions;
  ParticleStore& P = particles;
  // Threads take runs of blocks of about equal time at the last step (at the
  // first, of equal second-role counts).
  for_blocks_timed(P.size(), force_block_size(P.size()), s.second_offset, gather_block_seconds_,
                   [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t p = begin; p < end; ++p) {
      Vec3 force = P.force[p], torque = P.torque[p];
      const Vec3 xj = P.position[p];
      const double rj = P.radius[p];
      for (Index e = s.second_offset[p]; e < s.second_offset[p + 1]; ++e) {
        const Index k = s.second_list[e];  // (first in an earlier block)
        const Index i = s.first[k];
        const double normal_force = s.normal_force[k];
        // A contact without force (separated) holds no shear either, and a frozen
        // pair at rest gives zeros (see the force loop): nothing to add.
        if (normal_force == 0.0) {
          const LinkHistory& h = s.history[k];
          if (h.kind == InteractionKind::Contact || ((h.flags & kFrozenAtRest) && is_frozen(i) && is_frozen(p))) continue;
        }
        const PairFrame frame = pair_frame(P.position[i], xj);
        const double lever_j = 0.5 * (frame.distance - P.radius[i] + rj);
        const Vec3& shear = s.shear_force[k];
        force += -normal_force * frame.normal + shear;
        torque += s.moment[k] - lever_j * frame.normal.cross(shear);
      }
      P.force[p] = force;
      P.torque[p] = torque;
    }
  });
  // Wall and body contacts: few, added in list order (deterministic).
  for (Wall& w : walls) w.force.setZero();
  for (RigidBody& b : bodies) {
    b.force.setZero();
    b.torque.setZero();
  }
  const std::size_t n_walls = walls.size();
  double friction = 0.0, plastic = 0.0;
  for (const BodyContact& bc : body_contacts) {
    friction += bc.dissipated;
    plastic += bc.plastic;
    if (bc.normal_force == 0.0) continue;
    P.force[bc.particle] += bc.force_on_particle;
    P.torque[bc.particle] += bc.torque_on_particle;
    elastic_ += bc.stored;
    if (bc.body < n_walls) {
      walls[bc.body].force -= bc.force_on_particle;
    } else {
      RigidBody& b = bodies[bc.body - n_walls];
      b.force -= bc.force_on_particle;
      b.torque -= (bc.contact_point - b.position).cross(bc.force_on_particle);
    }
  }
  energy.friction += friction;
  energy.plastic += plastic;
}

void Simulation::integrate() {
  ParticleStore& P = particles;
  const double step = dt;
  const double alpha = params.simulation.damping;
  const Vec3 gravity = params.simulation.gravity;
  // Per block: kinetic energy, damping dissipation, gravity work, boundary work;
  // and the largest squared speed over the step, whose time integral bounds
  // every DE's displacement since the last neighbour build (no copy of the
  // positions at the build is kept: 24 bytes per DE, and a stream per step).
  struct Partial {
    std::array<double, 4> acc{};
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
  for_blocks(P.size(), [&](std::size_t begin, std::size_t end, std::size_t block) {
    Partial& part = partial[block];
    auto& acc = part.acc;
    IntegrateTerms terms;
    for (std::size_t chunk = begin; chunk < end; chunk += kIntegrateChunk) {
      const int count = static_cast<int>(std::min(kIntegrateChunk, end - chunk));
      integrate_chunk(context, chunk, count, terms);
      // In DE order (adding a zero to a sum that starts at +0 changes no bit).
      for (int q = 0; q < count; ++q) {
        acc[0] += terms.kinetic[q];
        acc[1] -= terms.damping[q];
        if (region) part.damping_by_region[region[chunk + q] & 3u] -= terms.damping[q];
        acc[2] += terms.gravity[q];
        acc[3] -= terms.boundary[q];
        part.max_speed2 = std::max(part.max_speed2, terms.speed2[q]);
      }
    }
  });
  std::array<double, 4> sums{};
  double max_speed2 = 0.0;
  std::array<double, 4> damping_by_region{};
  for (const Partial& part : partial) {
    for (int a = 0; a < 4; ++a) sums[a] += part.acc[a];
    for (int a = 0; a < 4; ++a) damping_by_region[a] += part.damping_by_region[a];
    max_speed2 = std::max(max_speed2, part.max_speed2);
  }
  double kinetic = sums[0];
  const EnergyLedger before = energy;
  energy.damping += sums[1];
  for (int a = 0; a < 4; ++a) energy.damping_by_region[a] += region ? damping_by_region[a] : a == 0 ? sums[1] : 0.0;
  energy.gravity_work += sums[2];
  energy.boundary_work += sums[3];
  // |x(t) - x(build)| <= sum over the steps of |v| dt <= sum of max |v| dt: a bound,
  // so the list may be rebuilt a little earlier than needed, never later. The
  // forces do not depend on when it is rebuilt (a pair leaves or joins the list
  // only while it is apart, without force or history).
  const double largest_displacement = std::sqrt(max_speed2) * step;
  max_displacement_ += largest_displacement;
  max_displacement_bodies_ += largest_displacement;

  for (Wall& w : walls) {
    // w.force is what the DEs exert on the wall: the wall does minus its power.
    energy.boundary_work -= w.force.dot(w.velocity) * step;
    w.point += w.velocity * step;
  }
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    RigidBody& body = bodies[b];
    const Mat3 rotation = body.orientation.toRotationMatrix();
    const Mat3 inertia = rotation * body.inertia_body.asDiagonal() * rotation.transpose();
    if (body.fixed) {
      energy.boundary_work -= (body.force.dot(body.velocity) + body.torque.dot(body.angular_velocity)) * step;
      kinetic += 0.5 * body.mass * body.velocity.squaredNorm() + 0.5 * body.angular_velocity.dot(inertia * body.angular_velocity);
    } else {
      const Vec3 v_old = body.velocity, w_old = body.angular_velocity;
      const Vec3 force = body.force + body.mass * gravity;
      const Vec3 v_new = v_old + force * (step / body.mass);
      const Vec3 w_new = w_old + inertia.inverse() * (body.torque - w_old.cross(inertia * w_old)) * step;
      kinetic += 0.5 * body.mass * v_old.dot(v_new) + 0.5 * w_old.dot(inertia * w_new);
      energy.gravity_work += body.mass * gravity.dot(0.5 * (v_old + v_new)) * step;
      body.velocity = v_new;
      body.angular_velocity = w_new;
    }
    body.position += body.velocity * step;
    const double angle = body.angular_velocity.norm() * step;
    if (angle > 0.0) {
      body.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, body.angular_velocity / body.angular_velocity.norm())) *
                         body.orientation;
      body.orientation.normalize();
    }
    body_rotation_since_build_[b] += angle;
  }
  kinetic_ = kinetic;
  // These works are those of the step's forces over [t - dt/2, t + dt/2]: half of
  // it lies past the instant t at which the kinetic and elastic energies are taken.
  half_step_ahead_.damping = 0.5 * (energy.damping - before.damping);
  half_step_ahead_.gravity_work = 0.5 * (energy.gravity_work - before.gravity_work);
  half_step_ahead_.boundary_work = 0.5 * (energy.boundary_work - before.boundary_work);
}

double Simulation::compute_elastic_energy() const {
  // Contacts: (1/2) K_n g^2 + (1/2) |F_s|^2 / K_s, at the current positions.
  const InteractionStore& s = interactions;
  const ParticleStore& P = particles;
  const double ks_over_kn = params.concrete.ks_over_kn;
  // Links: the law's recoverable energy plus the shear and rolling springs.
  const auto sums = deterministic_sums<1>(s.size(), [&](std::size_t k, auto& acc) {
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
          acc[0] += concrete_contact_stored_energy(c, h, reference - distance) + shear_energy;
          return;
        }
        const double overlap = reference - distance;
        if (overlap <= 0.0) return;
        acc[0] += 0.5 * kn * overlap * overlap + shear_energy;
        return;
      }
      case InteractionKind::ConcreteLink: {
        const ConcreteLinkConstants c = concrete_link_constants(ri, rj, h.d_init, params.concrete, tan_friction_);
        acc[0] += concrete_stored_energy(c, h, distance - h.d_init) +
                  shear_moment_stored_energy(s.shear_force[k], s.moment[k], c.shear_stiffness, c.rolling_stiffness);
        return;
      }
      case InteractionKind::SteelLink: {
        const SteelLinkConstants c = steel_link_constants(ri, rj, h.d_init, params.steel);
        acc[0] += steel_stored_energy(c, h, distance - h.d_init) +
                  shear_moment_stored_energy(s.shear_force[k], s.moment[k], c.shear_stiffness, c.rolling_stiffness);
        return;
      }
    }
  });
  double total = sums[0];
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

double Simulation::estimate_critical_dt(double contact_margin) const {
  // Gershgorin bound on the largest eigenvalue of M^-1/2 K M^-1/2 (translation
  // and rotation), with every link at its stiffest state (SPEC 2), every current
  // neighbour pair within contact_margin of touching as a contact, and at least
  // one contact per DE with a DE of its own size. Leapfrog is stable for
  // dt < 2 / sqrt(lambda_max).
  const ParticleStore& P = particles;
  const std::size_t n = P.size();
  if (n == 0) return 1.0;
  const double ks_over_kn = params.concrete.ks_over_kn;
  const double stiffest = params.concrete.law == ConcreteLaw::Hardening ? std::max(1.0, 1.0 / params.concrete.zeta2) : 1.0;
  // Contacts that compact reach K_n / zeta2 on CD too.
  const double contact_stiffest = params.concrete.contact_hardening ? stiffest : 1.0;
  const double body_stiffest = params.missile.contact_hardening ? stiffest : 1.0;
  std::vector<double> lambda_translation(n, 0.0), lambda_rotation(n, 0.0);
  auto add_pair = [&](Index i, Index j, double kn, double ks, double kr) {
    const double mi = P.mass[i], mj = P.mass[j], Ii = P.inertia(i), Ij = P.inertia(j);
    const double ri = P.radius[i], rj = P.radius[j];
    const double k = std::max(kn, ks);
    lambda_translation[i] += k / mi + k / std::sqrt(mi * mj) + ks * ri / std::sqrt(mi * Ii) + ks * rj / std::sqrt(mi * Ij);
    lambda_translation[j] += k / mj + k / std::sqrt(mi * mj) + ks * rj / std::sqrt(mj * Ij) + ks * ri / std::sqrt(mj * Ii);
    lambda_rotation[i] += (ks * ri * ri + kr) / Ii + (ks * ri * rj + kr) / std::sqrt(Ii * Ij) + ks * ri / std::sqrt(Ii * mi) + ks * ri / std::sqrt(Ii * mj);
    lambda_rotation[j] += (ks * rj * rj + kr) / Ij + (ks * ri * rj + kr) / std::sqrt(Ii * Ij) + ks * rj / std::sqrt(Ij * mj) + ks * rj / std::sqrt(Ij * mi);
  };
  for (std::size_t k = 0; k < interactions.size(); ++k) {
    const Index i = interactions.first[k], j = interactions.second[k];
    const double d_init = interactions.history[k].d_init;
    switch (interactions.history[k].kind) {
      case InteractionKind::Contact:
        if ((P.position[j] - P.position[i]).norm() >= P.radius[i] + P.radius[j] + contact_margin) break;
        add_pair(i, j, contact_stiffest * contact_kn(i, j), ks_over_kn * contact_kn(i, j), 0.0);
        break;
      case InteractionKind::ConcreteLink: {
        const ConcreteLinkConstants c = concrete_link_constants(P.radius[i], P.radius[j], d_init, params.concrete, tan_friction_);
        add_pair(i, j, stiffest * c.normal_stiffness, c.shear_stiffness, c.rolling_stiffness);
        break;
      }
      case InteractionKind::SteelLink: {
        const SteelLinkConstants c = steel_link_constants(P.radius[i], P.radius[j], d_init, params.steel);
        add_pair(i, j, c.normal_stiffness, c.shear_stiffness, c.rolling_stiffness);
        break;
      }
    }
  }
  double lambda_max = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const double kn = params.concrete.young_pa * P.radius[p];
    const double ks = ks_over_kn * kn;
    const double m = P.mass[p], I = P.inertia(p), r = P.radius[p];
    // One contact with a DE of the same size (for DEs with no neighbour yet), and
    // the wall and body contacts (K_n = E R, immovable partner).
    const double own_t = 2.0 * std::max(contact_stiffest * kn, ks) / m + 2.0 * ks * r / std::sqrt(m * I);
    const double own_r = 2.0 * ks * r * r / I + 2.0 * ks * r / std::sqrt(I * m);
    const double wall_t = std::max(body_stiffest * kn, ks) / m + ks * r / std::sqrt(m * I);
    const double wall_r = ks * r * r / I + ks * r / std::sqrt(I * m);
    lambda_max = std::max({lambda_max, lambda_translation[p] + wall_t, lambda_rotation[p] + wall_r, own_t, own_r});
  }
  return 2.0 / std::sqrt(lambda_max);
}

}  // namespace demcrete
