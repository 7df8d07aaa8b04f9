// A run on several MPI ranks (docs/parallel.md): every rank holds every DE and
// interaction; each steps its own share of the DEs, a contiguous run of whole
// blocks in the DEs' spatial order (a piece of the slab), and after each phase
// the ranks share what the others read of it: the interactions and DEs at the
// borders of the shares. A DE's sums are taken by one rank in the order one rank
// takes them, so the results are the same bits on any number of ranks. With one
// rank nothing here does anything.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>

#include "contact/neighbour_search.hpp"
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

// One exchange of a route (Simulation::BorderRoute): this rank packs each item
// it sends into a Record (pack(item, record)), sends each peer its own, and
// writes back what it receives (unpack(item, record)).
template <class Record, class Route, class Pack, class Unpack>
void share_border(const Route& route, Pack&& pack, Unpack&& unpack) {
  std::vector<Record> out(route.send_item.size()), in(route.recv_item.size());
  for (std::size_t e = 0; e < out.size(); ++e) pack(route.send_item[e], out[e]);
  comm::exchange(route.send_peer, route.send_begin, out.data(), route.recv_peer, route.recv_begin, in.data(),
                 sizeof(Record));
  for (std::size_t e = 0; e < in.size(); ++e) unpack(route.recv_item[e], in[e]);
}

// A route's side from (peer, item) pairs, in any order and possibly repeated:
// the items of each peer once each, peers and items in increasing order.
void set_side(std::vector<std::pair<int, Index>>& pairs, std::vector<int>& peer, std::vector<std::size_t>& begin,
              std::vector<Index>& item) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  peer.clear();
  begin.assign(1, 0);
  item.clear();
  for (const auto& [r, i] : pairs) {
    if (peer.empty() || peer.back() != r) {
      if (!peer.empty()) begin.push_back(item.size());
      peer.push_back(r);
    }
    item.push_back(i);
  }
  if (!peer.empty()) begin.push_back(item.size());
}

// A route from what this rank sends (to) and receives (from), as (peer, item) pairs.
template <class Route>
void set_route(Route& route, std::vector<std::pair<int, Index>>& to, std::vector<std::pair<int, Index>>& from) {
  set_side(to, route.send_peer, route.send_begin, route.send_item);
  set_side(from, route.recv_peer, route.recv_begin, route.recv_item);
}

// fn(peer, item) for each item of one side of a route.
template <class Fn>
void each_item(const std::vector<int>& peer, const std::vector<std::size_t>& begin, const std::vector<Index>& item,
               Fn&& fn) {
  for (std::size_t i = 0; i < peer.size(); ++i)
    for (std::size_t e = begin[i]; e < begin[i + 1]; ++e) fn(peer[i], item[e]);
}

}  // namespace

int Simulation::rank_of(Index p) const {
  return static_cast<int>(std::upper_bound(rank_des_.begin(), rank_des_.end(), static_cast<std::size_t>(p)) -
                          rank_des_.begin()) - 1;
}

void Simulation::assign_ranks() {
  const int ranks = comm::ranks();
  if (ranks <= 1) return;
  const std::size_t n = particles.size();
  const InteractionStore& s = interactions;
  // The shares, and the routes between them, are those of this build of the list.
  if (ranks_assigned_at_ == rebuild_count && !rank_des_.empty() && rank_des_.back() == n) return;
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
  const std::vector<std::size_t> old_shares = ranks_current() ? rank_des_ : std::vector<std::size_t>();
  rank_des_.assign(ranks + 1, n);
  rank_des_[0] = 0;
  for (int r = 1; r < ranks; ++r) {
    const double target = before[units] * r / ranks;
    const auto u = static_cast<std::size_t>(std::lower_bound(before.begin(), before.end(), target) - before.begin());
    rank_des_[r] = std::min(n, std::max(rank_des_[r - 1], u * kBlock));
  }
  // For the tests (DEMCRETE_TEST_MOVE_SHARES=1, docs/parallel.md): at every
  // other build each cut one block further, so that DEs change rank often,
  // which must change no bit.
  static const bool move_for_tests = [] {
    const char* v = std::getenv("DEMCRETE_TEST_MOVE_SHARES");
    return v && std::string(v) == "1";
  }();
  if (move_for_tests && rebuild_count % 2 == 1)
    for (int r = 1; r < ranks; ++r) rank_des_[r] = std::min(n, std::max(rank_des_[r - 1], rank_des_[r] + kBlock));
  ranks_assigned_at_ = rebuild_count;
  if (!old_shares.empty()) migrate_interaction_state(old_shares);
  // The border: the interactions between this rank's DEs and another's. Since
  // first < second, the rank that steps one (it steps `first`) comes before
  // the rank whose gather reads it (it steps `second`).
  std::vector<std::pair<int, Index>> to, from;
  for (std::size_t k = s.first_offset[rank_des_[rank_]]; k < s.first_offset[rank_des_[rank_ + 1]]; ++k)
    if (const int r = rank_of(s.second[k]); r != rank_) to.emplace_back(r, static_cast<Index>(k));
  for (std::size_t p = rank_des_[rank_]; p < rank_des_[rank_ + 1]; ++p)
    for (std::size_t e = s.second_offset[p]; e < s.second_offset[p + 1]; ++e) {
      const Index k = s.second_list[e];
      if (const int r = rank_of(s.first[k]); r != rank_) from.emplace_back(r, k);
    }
  set_route(border_interactions_, to, from);
  // The DEs another rank reads: the ends of the border interactions (the force
  // loop reads `second`, the gather `first`). The wall and body contacts are
  // computed by their DEs' ranks and shared as contacts (share_body_contacts).
  const BorderRoute& links = border_interactions_;
  to.clear();
  from.clear();
  each_item(links.send_peer, links.send_begin, links.send_item, [&](int r, Index k) {
    to.emplace_back(r, s.first[k]);
    from.emplace_back(r, s.second[k]);
  });
  each_item(links.recv_peer, links.recv_begin, links.recv_item, [&](int r, Index k) {
    to.emplace_back(r, s.second[k]);
    from.emplace_back(r, s.first[k]);
  });
  BorderRoute& route = border_des_;
  set_route(route, to, from);
  // What a step sends, over all ranks (summary.json).
  std::vector<unsigned long long> sent = {links.send_item.size(), route.send_item.size(),
                                          links.send_peer.size() + route.send_peer.size()};
  comm::sum_over_ranks(sent);
  border_interaction_records_ = sent[0];
  border_de_records_ = sent[1];
  border_messages_ = sent[2];
}

std::pair<std::size_t, std::size_t> Simulation::own_des() const {
  if (!ranks_current()) return {0, comm::rank() == 0 ? particles.size() : 0};
  return {rank_des_[rank_], rank_des_[rank_ + 1]};
}

std::pair<std::size_t, std::size_t> Simulation::own_interactions() const {
  if (!ranks_current()) return {0, comm::rank() == 0 ? interactions.size() : 0};
  return {interactions.first_offset[rank_des_[rank_]], interactions.first_offset[rank_des_[rank_ + 1]]};
}

void Simulation::find_candidate_pairs() {
  if (!ranks_current()) {
    find_pairs(particles.position, particles.radius, 1.0, skin_, pair_buffer_);
    return;
  }
  // Each rank searches the pairs whose `first` is in its share (every position
  // is shared before a build), and every rank receives every rank's: the whole
  // list, in the order one rank finds it.
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  find_pairs(particles.position, particles.radius, 1.0, skin_, pair_buffer_, rank_des_[rank_], rank_des_[rank_ + 1]);
  std::vector<unsigned long long> counts(ranks, 0);
  counts[rank_] = pair_buffer_.size();
  comm::sum_over_ranks(counts);
  std::vector<std::size_t> begin(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) begin[r + 1] = begin[r] + counts[r];
  const std::size_t own = pair_buffer_.size();
  pair_buffer_.resize(begin[ranks]);
  std::copy_backward(pair_buffer_.begin(), pair_buffer_.begin() + own, pair_buffer_.begin() + begin[rank_] + own);
  comm::share_pieces(pair_buffer_, begin);
}

std::vector<std::size_t> Simulation::interaction_pieces() const {
  std::vector<std::size_t> begin(rank_des_.size());
  for (std::size_t r = 0; r < begin.size(); ++r) begin[r] = interactions.first_offset[rank_des_[r]];
  return begin;
}

void Simulation::share_interaction_bytes(std::vector<std::uint8_t>& bytes) const {
  comm::share_pieces(bytes, interaction_pieces());
}

void Simulation::migrate_interaction_state(const std::vector<std::size_t>& old_shares) {
  if (state_shared_ || old_shares == rank_des_) return;  // every rank's copy is up to date, or nothing moved
  // Rank q held the DEs [old_shares[q], old_shares[q + 1]) up to date; rank r
  // steps [rank_des_[r], rank_des_[r + 1]) from now on: q sends r the state of
  // the interactions of the DEs in both (their `first`).
  const InteractionStore& st = interactions;
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  std::vector<std::pair<int, Index>> to, from;
  const auto overlap = [&](int q, int r, std::vector<std::pair<int, Index>>& out, int peer) {
    const std::size_t lo = std::max(old_shares[q], rank_des_[r]), hi = std::min(old_shares[q + 1], rank_des_[r + 1]);
    if (lo < hi)
      for (std::size_t k = st.first_offset[lo]; k < st.first_offset[hi]; ++k) out.emplace_back(peer, static_cast<Index>(k));
  };
  for (int r = 0; r < ranks; ++r)
    if (r != rank_) {
      overlap(rank_, r, to, r);
      overlap(r, rank_, from, r);
    }
  BorderRoute route;
  set_route(route, to, from);
  send_interaction_state(route);
}

void Simulation::send_interaction_state(const BorderRoute& route) {
  InteractionStore& s = interactions;
  share_border<BorderState>(
      route, [&](Index k, BorderState& b) { b = {s.history[k], s.normal_force[k], s.shear_force[k], s.moment[k]}; },
      [&](Index k, const BorderState& b) {
        s.history[k] = b.history;
        s.normal_force[k] = b.normal_force;
        s.shear_force[k] = b.shear;
        s.moment[k] = b.moment;
      });
}

void Simulation::share_interaction_state() {
  if (rank_des_.empty()) return;
  // Each rank has stepped the interactions of which its DEs are `first`; the
  // gather of the others' DEs needs those at the border, copied here. The rest
  // is copied only when the whole store is read (share_state).
  send_interaction_state(border_interactions_);
  state_shared_ = forces_shared_ = false;  // the gather is still to come
}

void Simulation::share_body_contacts() {
  if (rank_des_.empty() || body_contacts.empty()) return;  // (every rank holds the same list)
  // Each rank has computed the contacts of its own DEs; every rank sums them all
  // on the walls and bodies, in list order. Copied in pieces by owner: the
  // contacts of rank 0's DEs in list order, then rank 1's, ...
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  const std::size_t n = body_contacts.size();
  std::vector<int> owner(n);
  std::vector<std::size_t> begin(ranks + 1, 0);
  for (std::size_t c = 0; c < n; ++c) {
    owner[c] = rank_of(body_contacts[c].particle);
    ++begin[owner[c] + 1];
  }
  for (int r = 0; r < ranks; ++r) begin[r + 1] += begin[r];
  std::vector<std::size_t> slot(n), next(begin.begin(), begin.end() - 1);
  for (std::size_t c = 0; c < n; ++c) slot[c] = next[owner[c]]++;
  std::vector<BodyContact> by_owner(n);
  for (std::size_t c = 0; c < n; ++c)
    if (owner[c] == rank_) by_owner[slot[c]] = body_contacts[c];
  comm::share_pieces(by_owner, begin);
  for (std::size_t c = 0; c < n; ++c) body_contacts[c] = by_owner[slot[c]];
}

void Simulation::share_kinematics() {
  if (rank_des_.empty()) return;
  // After the integration: the kinematics of the DEs another rank reads next step.
  ParticleStore& P = particles;
  share_border<BorderDe>(
      border_des_,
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
  const std::vector<std::size_t> begin = interaction_pieces();
  comm::share_pieces(s.history, begin);
  comm::share_pieces(s.shear_force, begin);
  comm::share_pieces(s.moment, begin);
  comm::share_pieces(s.normal_force, begin);
}

}  // namespace demcrete
