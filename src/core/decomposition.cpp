// A run on several MPI ranks (docs/parallel.md): every rank holds every DE and
// interaction; each steps its own share of the DEs, a contiguous run of whole
// blocks in the DEs' spatial order (a piece of the slab), and after each phase
// the pieces are copied to every rank. A DE's sums are taken by one rank in the
// order one rank takes them, so the results are the same bits on any number of
// ranks. With one rank nothing here does anything.
#include <algorithm>

#include "core/comm.hpp"
#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace demcrete {

void Simulation::assign_ranks() {
  const int ranks = comm::ranks();
  if (ranks <= 1) return;
  const std::size_t n = particles.size();
  if (ranks_assigned_at_ == rebuild_count && !rank_des_.empty() && rank_des_.back() == n) return;
  rank_ = comm::rank();
  // Whole blocks of kBlock DEs (the integration's sums, core/integrate.cpp; the
  // force loop's blocks divide them), each weighed by its interactions and DEs,
  // shared out in order so that each rank gets about the same weight. The same
  // store on every rank gives the same shares on every rank.
  const InteractionStore& s = interactions;
  const std::size_t units = block_count(n);
  std::vector<double> before(units + 1, 0.0);
  for (std::size_t u = 0; u < units; ++u) {
    const std::size_t lo = u * kBlock, hi = std::min(n, lo + kBlock);
    const double work = s.first_offset.size() == n + 1
                            ? static_cast<double>(s.first_offset[hi] - s.first_offset[lo]) +
                                  static_cast<double>(s.second_offset[hi] - s.second_offset[lo])
                            : 0.0;
    before[u + 1] = before[u] + work + static_cast<double>(hi - lo);
  }
  rank_des_.assign(ranks + 1, n);
  rank_des_[0] = 0;
  for (int r = 1; r < ranks; ++r) {
    const double target = before[units] * r / ranks;
    const std::size_t u = static_cast<std::size_t>(std::lower_bound(before.begin(), before.end(), target) - before.begin());
    rank_des_[r] = std::min(n, std::max(rank_des_[r - 1], u * kBlock));
  }
  ranks_assigned_at_ = rebuild_count;
  // The border: interactions whose `second` another rank steps.
  const auto owner = [&](Index p) {
    return static_cast<std::size_t>(std::upper_bound(rank_des_.begin(), rank_des_.end(), static_cast<std::size_t>(p)) -
                                    rank_des_.begin()) - 1;
  };
  border_interactions_.clear();
  border_begin_.assign(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) {
    border_begin_[r] = border_interactions_.size();
    for (Index k = s.first_offset[rank_des_[r]]; k < s.first_offset[rank_des_[r + 1]]; ++k)
      if (owner(s.second[k]) != static_cast<std::size_t>(r)) border_interactions_.push_back(k);
  }
  border_begin_[ranks] = border_interactions_.size();
}

namespace {

// What the gather of the other DE reads of an interaction the step changed.
struct BorderState {
  LinkHistory history;
  double normal_force;
  double shear[3], moment[3];
};

}  // namespace

void Simulation::share_interaction_state() {
  if (rank_des_.empty()) return;
  // Each rank has stepped the interactions of which its DEs are `first`; the
  // gather of the others' DEs needs those at the border, copied here. The rest
  // is copied only when the whole store is read (share_state).
  InteractionStore& s = interactions;
  std::vector<BorderState> border(border_interactions_.size());
  for (std::size_t e = border_begin_[rank_]; e < border_begin_[rank_ + 1]; ++e) {
    const Index k = border_interactions_[e];
    BorderState& b = border[e];
    b.history = s.history[k];
    b.normal_force = s.normal_force[k];
    for (int a = 0; a < 3; ++a) b.shear[a] = s.shear_force[k][a], b.moment[a] = s.moment[k][a];
  }
  comm::share_pieces(border, border_begin_);
  for (std::size_t e = 0; e < border.size(); ++e) {
    if (e == border_begin_[rank_]) e = border_begin_[rank_ + 1];  // its own
    if (e >= border.size()) break;
    const Index k = border_interactions_[e];
    const BorderState& b = border[e];
    s.history[k] = b.history;
    s.normal_force[k] = b.normal_force;
    s.shear_force[k] = Vec3(b.shear[0], b.shear[1], b.shear[2]);
    s.moment[k] = Vec3(b.moment[0], b.moment[1], b.moment[2]);
  }
  state_shared_ = false;
}

void Simulation::share_state() {
  if (rank_des_.empty() || state_shared_) return;
  state_shared_ = true;
  InteractionStore& s = interactions;
  std::vector<std::size_t> begin(rank_des_.size());
  for (std::size_t r = 0; r < begin.size(); ++r) begin[r] = s.first_offset[rank_des_[r]];
  comm::share_pieces(s.history, begin);
  comm::share_pieces(s.shear_force, begin);
  comm::share_pieces(s.moment, begin);
  comm::share_pieces(s.normal_force, begin);
}

void Simulation::share_forces() {
  if (rank_des_.empty()) return;
  comm::share_pieces(particles.force, rank_des_);
  comm::share_pieces(particles.torque, rank_des_);
}

void Simulation::share_kinematics() {
  if (rank_des_.empty()) return;
  comm::share_pieces(particles.position, rank_des_);
  comm::share_pieces(particles.velocity, rank_des_);
  comm::share_pieces(particles.angular_velocity, rank_des_);
}

}  // namespace demcrete
