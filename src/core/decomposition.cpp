// A run on several MPI ranks (docs/parallel.md): every rank holds every DE and
// interaction; each steps its own share of the DEs, a contiguous run of whole
// blocks in the DEs' spatial order (a piece of the slab), and after each phase
// the ranks share what the others read of it: the interactions and DEs at the
// borders of the shares. A DE's sums are taken by one rank in the order one rank
// takes them, so the results are the same bits on any number of ranks. With one
// rank nothing here does anything.
#include <algorithm>
#include <cstdint>
#include <utility>

#include "core/comm.hpp"
#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace demcrete {

namespace {

// What the gather of the other DE reads of an interaction the step changed.
struct BorderState {
  LinkHistory history;
  double normal_force;
  Vec3 shear, moment;
};

// What the step reads of another rank's DE.
struct BorderDe {
  Vec3 position, velocity, angular_velocity;
};

// items[begin[r] .. begin[r + 1]) are rank r's: this rank packs its own into a
// Record each (pack(item, record)), every rank receives every rank's, and the
// others' are written back (unpack(item, record)).
template <class Record, class Pack, class Unpack>
void share_border(const std::vector<Index>& items, const std::vector<std::size_t>& begin, int rank, Pack&& pack,
                  Unpack&& unpack) {
  std::vector<Record> records(items.size());
  for (std::size_t e = begin[rank]; e < begin[rank + 1]; ++e) pack(items[e], records[e]);
  comm::share_pieces(records, begin);
  for (std::size_t e = 0; e < begin[rank]; ++e) unpack(items[e], records[e]);
  for (std::size_t e = begin[rank + 1]; e < items.size(); ++e) unpack(items[e], records[e]);
}

// For each rank r in turn, the indices i in range(r) (a pair lo, hi) for which
// keep(r, i), into `items`, rank r's from begin[r] (ranks + 1 entries).
template <class Range, class Keep>
void list_by_rank(int ranks, Range&& range, Keep&& keep, std::vector<Index>& items, std::vector<std::size_t>& begin) {
  items.clear();
  begin.assign(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) {
    begin[r] = items.size();
    const auto [lo, hi] = range(r);
    for (std::size_t i = lo; i < hi; ++i)
      if (keep(r, i)) items.push_back(static_cast<Index>(i));
  }
  begin[ranks] = items.size();
}

}  // namespace

void Simulation::assign_ranks() {
  const int ranks = comm::ranks();
  if (ranks <= 1) return;
  const std::size_t n = particles.size();
  const InteractionStore& s = interactions;
  const auto owner = [&](Index p) {
    return static_cast<int>(std::upper_bound(rank_des_.begin(), rank_des_.end(), static_cast<std::size_t>(p)) -
                            rank_des_.begin()) - 1;
  };
  if (ranks_assigned_at_ != rebuild_count || rank_des_.empty() || rank_des_.back() != n) {
    rank_ = comm::rank();
    // Whole blocks of kBlock DEs (the integration's sums, core/integrate.cpp; the
    // force loop's blocks divide them), each weighed by its interactions and DEs,
    // shared out in order so that each rank gets about the same weight. The same
    // store on every rank gives the same shares on every rank.
    const std::size_t units = block_count(n);
    std::vector<double> before(units + 1, 0.0);
    for (std::size_t u = 0; u < units; ++u) {
      const std::size_t lo = u * kBlock, hi = std::min(n, lo + kBlock);
      const double work = static_cast<double>(s.first_offset[hi] - s.first_offset[lo]) +
                          static_cast<double>(s.second_offset[hi] - s.second_offset[lo]);
      before[u + 1] = before[u] + work + static_cast<double>(hi - lo);
    }
    rank_des_.assign(ranks + 1, n);
    rank_des_[0] = 0;
    for (int r = 1; r < ranks; ++r) {
      const double target = before[units] * r / ranks;
      const auto u = static_cast<std::size_t>(std::lower_bound(before.begin(), before.end(), target) - before.begin());
      rank_des_[r] = std::min(n, std::max(rank_des_[r - 1], u * kBlock));
    }
    ranks_assigned_at_ = rebuild_count;
    // The border: the interactions whose `second` another rank steps.
    list_by_rank(
        ranks,
        [&](int r) { return std::pair<std::size_t, std::size_t>(s.first_offset[rank_des_[r]], s.first_offset[rank_des_[r + 1]]); },
        [&](int r, std::size_t k) { return owner(s.second[k]) != r; }, border_interactions_, border_begin_);
    border_des_at_ = -1;
  }
  if (border_des_at_ == rebuild_count + body_rebuild_count) return;
  // The DEs another rank reads: both ends of a border interaction (the force
  // loop reads its `second`, the gather its `first`), and every DE touching a
  // wall or body (every rank computes those contacts).
  std::vector<std::uint8_t> read_elsewhere(n, 0);
  for (Index k : border_interactions_) read_elsewhere[s.first[k]] = read_elsewhere[s.second[k]] = 1;
  for (const BodyContact& bc : body_contacts) read_elsewhere[bc.particle] = 1;
  list_by_rank(
      ranks, [&](int r) { return std::pair<std::size_t, std::size_t>(rank_des_[r], rank_des_[r + 1]); },
      [&](int, std::size_t p) { return read_elsewhere[p] != 0; }, border_des_, border_des_begin_);
  border_des_at_ = rebuild_count + body_rebuild_count;
}

void Simulation::share_interaction_state() {
  if (rank_des_.empty()) return;
  // Each rank has stepped the interactions of which its DEs are `first`; the
  // gather of the others' DEs needs those at the border, copied here. The rest
  // is copied only when the whole store is read (share_state).
  InteractionStore& s = interactions;
  share_border<BorderState>(
      border_interactions_, border_begin_, rank_,
      [&](Index k, BorderState& b) { b = {s.history[k], s.normal_force[k], s.shear_force[k], s.moment[k]}; },
      [&](Index k, const BorderState& b) {
        s.history[k] = b.history;
        s.normal_force[k] = b.normal_force;
        s.shear_force[k] = b.shear;
        s.moment[k] = b.moment;
      });
  state_shared_ = forces_shared_ = false;  // the gather is still to come
}

void Simulation::share_kinematics() {
  if (rank_des_.empty()) return;
  // After the integration: the kinematics of the DEs another rank reads next step.
  ParticleStore& P = particles;
  share_border<BorderDe>(
      border_des_, border_des_begin_, rank_,
      [&](Index p, BorderDe& b) { b = {P.position[p], P.velocity[p], P.angular_velocity[p]}; },
      [&](Index p, const BorderDe& b) {
        P.position[p] = b.position;
        P.velocity[p] = b.velocity;
        P.angular_velocity[p] = b.angular_velocity;
      });
  kinematics_shared_ = false;
}

void Simulation::share_all_kinematics() {
  if (rank_des_.empty() || kinematics_shared_) return;
  kinematics_shared_ = true;
  comm::share_pieces(particles.position, rank_des_);
  comm::share_pieces(particles.velocity, rank_des_);
  comm::share_pieces(particles.angular_velocity, rank_des_);
}

void Simulation::share_des() {
  if (rank_des_.empty()) return;
  share_all_kinematics();
  if (forces_shared_) return;
  forces_shared_ = true;
  comm::share_pieces(particles.force, rank_des_);
  comm::share_pieces(particles.torque, rank_des_);
}

void Simulation::share_state() {
  if (rank_des_.empty()) return;
  share_des();
  if (state_shared_) return;
  state_shared_ = true;
  InteractionStore& s = interactions;
  std::vector<std::size_t> begin(rank_des_.size());
  for (std::size_t r = 0; r < begin.size(); ++r) begin[r] = s.first_offset[rank_des_[r]];
  comm::share_pieces(s.history, begin);
  comm::share_pieces(s.shear_force, begin);
  comm::share_pieces(s.moment, begin);
  comm::share_pieces(s.normal_force, begin);
}

}  // namespace demcrete
