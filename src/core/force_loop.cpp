// The force loop (SPEC 3, docs/performance.md): every interaction's step, by
// blocks of DEs, in batches through the vectorised kernel (core/link_kernel.cpp)
// and, for the rest, the general path (interaction_step, laws/interaction_step.hpp);
// then the gather of each DE's forces in a fixed order (the same bits on any
// thread count).
#include "core/simulation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/comm.hpp"
#include "core/link_kernel.hpp"
#include "core/parallel.hpp"
#include "laws/concrete_law.hpp"
#include "laws/interaction_step.hpp"

namespace demcrete {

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
  // first, of equal interaction counts); on several ranks, of this rank's blocks.
  const std::size_t first_block = rank_begin() / force_block, last_block = block_count(rank_end(), force_block);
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
    // virgin elastic links, of the links cracked in tension (never hardened), of
    // the elastic rebar links and of the frictional contacts; the general path
    // below takes the other interactions. Every sum
    // is then taken in increasing interaction order, as in one scalar pass: a
    // DE's sum gets its `second` terms from the DEs before it in the block, then
    // its own `first` terms.
    //
    // The interactions between two frozen DEs (fully fixed, at rest: a slab's
    // clamped border) whose last step gave exact zeros are skipped: their terms
    // are +0 or -0, and adding a zero to a sum that starts at +0 changes no bit.
    //
    // The `first` DE's sums are kept in registers while its interactions come
    // (the store is sorted by first, and first < second: nothing else adds to
    // them meanwhile), and written back when the next DE's begin; the same
    // additions in the same order, without a store and a reload between two.
    Index held = static_cast<Index>(begin);
    Vec3 held_force = Vec3::Zero(), held_torque = Vec3::Zero();
    const auto hold = [&](Index i) {
      if (i == held) return;
      block_force[held - begin] = held_force;
      block_torque[held - begin] = held_torque;
      held = i;
      held_force = block_force[i - begin];
      held_torque = block_torque[i - begin];
    };
    const double wake_at = wake_level;  // (a copy the compiler need not reload)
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
      for (; k_next < k_stop && count < kLinkBatch; ++k_next) {
        const Index k = k_next;
        if (apart_wake[k] > wake_at) continue;  // apart at rest, and still apart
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
        batch.max_opening_before[l] = h.max_opening;
        const bool elastic = h.state == LinkState::Elastic;
        const bool virgin = (h.kind == InteractionKind::ConcreteLink) & elastic & (h.max_closure == 0.0) &
                            (h.max_opening == 0.0);
        const bool rebar = (h.kind == InteractionKind::SteelLink) & elastic & (h.max_closure == 0.0);
        const bool cracked = (h.kind == InteractionKind::ConcreteLink) & (h.state == LinkState::Softening) &
                             (h.max_closure == 0.0) & (h.max_opening > 0.0);
        const bool contact = h.kind == InteractionKind::Contact;
        // A contact that has compacted (concrete.contact_hardening) takes the general path.
        const bool simple_contact = contact & (h.max_closure == 0.0);
        batch.lane[l] = virgin ? kVirginLink
                        : rebar ? kElasticRebar
                        : cracked ? kCrackedLink
                        : simple_contact ? kSimpleContact : kGeneralLane;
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
      }
      if (count == 0) break;
      batch.count = count;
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
        batch.max_opening_before[l] = batch.max_opening_before[0];
        batch.touch[l] = batch.touch[0];
        batch.contact_young[l] = batch.contact_young[0];
        batch.lane[l] = kGeneralLane;
      }
      // Which of the kernel's loops the batch needs, from its lanes (kept as
      // flags during the staging they made each lane wait on the last).
      bool has_rebar = false, has_contact = false, has_cracked = false;
      for (int l = 0; l < kLinkBatch; ++l) {
        has_rebar |= batch.lane[l] == kElasticRebar;
        has_contact |= batch.lane[l] == kSimpleContact;
        has_cracked |= batch.lane[l] == kCrackedLink;
      }
      batch.has_rebar = has_rebar;
      batch.has_contact = has_contact;
      batch.has_cracked = has_cracked;
      link_batch_kernel(kernel, batch);
      for (int l = 0; l < count; ++l) {
        const Index k = batch.index[l];
        const Index i = s.first[k], j = s.second[k];
        hold(i);
        Vec3& force_on_first = held_force;
        Vec3& torque_on_first = held_torque;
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
          if (fast == kCrackedLink) s.history[k].max_opening = batch.max_opening_after[l];  // (still Softening)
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
    block_force[held - begin] = held_force;
    block_torque[held - begin] = held_torque;
    for (std::size_t p = begin; p < end; ++p) {
      P.force[p] = block_force[p - begin];
      P.torque[p] = block_torque[p - begin];
    }
    partial[block] = terms;
  }, first_block, last_block);
  if (!rank_des_.empty()) {  // every rank's block sums, to be added in block order
    std::vector<std::size_t> pieces(rank_des_.size());
    for (std::size_t r = 0; r < pieces.size(); ++r) pieces[r] = block_count(rank_des_[r], force_block);
    comm::share_pieces(partial, pieces);
  }
  elastic_ = 0.0;
  for (const InteractionEnergy& p : partial) {
    energy.friction += p.friction;
    energy.plastic += p.plastic;
    energy.rupture += p.rupture;
    elastic_ += p.stored;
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
  const std::size_t block = force_block_size(P.size());
  for_blocks_timed(P.size(), block, s.second_offset, gather_block_seconds_,
                   [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t p = begin; p < end; ++p) {
      Vec3 force = P.force[p], torque = P.torque[p];
      const Vec3 xj = P.position[p];
      const double rj = P.radius[p];
      for (Index e = s.second_offset[p]; e < s.second_offset[p + 1]; ++e) {
        const Index k = s.second_list[e];  // (first in an earlier block)
        const Index i = s.second_list_first[e];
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
  }, rank_begin() / block, block_count(rank_end(), block));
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

}  // namespace demcrete
