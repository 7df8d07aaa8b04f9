// A run on several MPI ranks (docs/parallel.md): every rank holds every DE and
// interaction; each steps its own share of the DEs, a contiguous run of whole
// blocks in the DEs' spatial order (a piece of the slab), and after each phase
// the ranks share what the others read of it: the interactions and DEs at the
// borders of the shares. A DE's sums are taken by one rank in the order one rank
// takes them, so the results are the same bits on any number of ranks. With one
// rank nothing here does anything.
#include <algorithm>
#include <cstdint>

#include "core/comm.hpp"
#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace demcrete {

namespace {

// What the gather of the other DE reads of an interaction the step changed.
struct BorderState {
  LinkHistory history;
  double normal_force;
  double shear[3], moment[3];
};

// What the step reads of another rank's DE.
struct BorderDe {
  double position[3], velocity[3], angular_velocity[3];
};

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
    border_interactions_.clear();
    border_begin_.assign(ranks + 1, 0);
    for (int r = 0; r < ranks; ++r) {
      border_begin_[r] = border_interactions_.size();
      for (Index k = s.first_offset[rank_des_[r]]; k < s.first_offset[rank_des_[r + 1]]; ++k)
        if (owner(s.second[k]) != r) border_interactions_.push_back(k);
    }
    border_begin_[ranks] = border_interactions_.size();
    border_des_at_ = -1;
  }
  if (border_des_at_ == rebuild_count + body_rebuild_count) return;
  // The DEs another rank reads: both ends of a border interaction (the force
  // loop reads its `second`, the gather its `first`), and every DE touching a
  // wall or body (every rank computes those contacts).
  std::vector<std::uint8_t> read_elsewhere(n, 0);
  for (Index k : border_interactions_) read_elsewhere[s.first[k]] = read_elsewhere[s.second[k]] = 1;
  for (const BodyContact& bc : body_contacts) read_elsewhere[bc.particle] = 1;
  border_des_.clear();
  border_des_begin_.assign(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) {
    border_des_begin_[r] = border_des_.size();
    for (std::size_t p = rank_des_[r]; p < rank_des_[r + 1]; ++p)
      if (read_elsewhere[p]) border_des_.push_back(static_cast<Index>(p));
  }
  border_des_begin_[ranks] = border_des_.size();
  border_des_at_ = rebuild_count + body_rebuild_count;
}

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
  state_shared_ = forces_shared_ = false;  // the gather is still to come
}

void Simulation::share_kinematics() {
  if (rank_des_.empty()) return;
  // After the integration: the kinematics of the DEs another rank reads next step.
  ParticleStore& P = particles;
  std::vector<BorderDe> border(border_des_.size());
  for (std::size_t e = border_des_begin_[rank_]; e < border_des_begin_[rank_ + 1]; ++e) {
    const Index p = border_des_[e];
    for (int a = 0; a < 3; ++a)
      border[e].position[a] = P.position[p][a], border[e].velocity[a] = P.velocity[p][a],
      border[e].angular_velocity[a] = P.angular_velocity[p][a];
  }
  comm::share_pieces(border, border_des_begin_);
  for (std::size_t e = 0; e < border.size(); ++e) {
    if (e == border_des_begin_[rank_]) e = border_des_begin_[rank_ + 1];  // its own
    if (e >= border.size()) break;
    const Index p = border_des_[e];
    const BorderDe& b = border[e];
    P.position[p] = Vec3(b.position[0], b.position[1], b.position[2]);
    P.velocity[p] = Vec3(b.velocity[0], b.velocity[1], b.velocity[2]);
    P.angular_velocity[p] = Vec3(b.angular_velocity[0], b.angular_velocity[1], b.angular_velocity[2]);
  }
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
