// A run on several MPI ranks (docs/parallel.md): every rank holds every DE;
// each steps its own share of them, a contiguous run of whole blocks in the DEs'
// spatial order (a piece of the slab), and holds the interactions of its DEs
// (as `first`) and its ghosts (those of earlier ranks' DEs whose `second` it
// steps). After each phase the ranks share what the others read of it: the
// interactions and DEs at the borders of the shares (a build's own exchange:
// core/ghost_layer.cpp). A DE's sums are taken by one rank in the order one
// rank takes them, so the results are the same bits on any number of ranks.
// With one rank nothing here does anything.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/comm.hpp"
#include "core/decomposition_exchange.hpp"
#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace demcrete {

namespace {

using exchange::BorderDe;
using exchange::send_to_ranks;

// What the gather of the other DE reads of an interaction the step changed.
struct BorderState {
  LinkHistory history;
  double normal_force;
  Vec3 shear, moment;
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

// An interaction whole, for the rank that steps it from now on (its `first` DE
// changed rank) or reads it in its gather (a ghost).
struct InteractionRecord {
  Index first, second;
  LinkHistory history;
  double normal_force;
  Vec3 shear, moment;
};

InteractionRecord record_of(const InteractionStore& s, std::size_t k) {
  return {s.first[k], s.second[k], s.history[k], s.normal_force[k], s.shear_force[k], s.moment[k]};
}

// fn(array, field) for each array of the store and the field of a record it holds.
template <class Fn>
void each_array_and_field(InteractionStore& s, Fn&& fn) {
  fn(s.first, &InteractionRecord::first);
  fn(s.second, &InteractionRecord::second);
  fn(s.history, &InteractionRecord::history);
  fn(s.normal_force, &InteractionRecord::normal_force);
  fn(s.shear_force, &InteractionRecord::shear);
  fn(s.moment, &InteractionRecord::moment);
}

}  // namespace

int Simulation::rank_of(Index p) const {
  return static_cast<int>(std::upper_bound(rank_des_.begin(), rank_des_.end(), static_cast<std::size_t>(p)) -
                          rank_des_.begin()) - 1;
}

double Simulation::sum_in_store_blocks(const std::function<double(std::size_t)>& term) const {
  // deterministic_sums over the whole store, which no rank holds (several ranks,
  // each its own interactions: in rank order, the whole store's). Its blocks of
  // kBlock interactions, numbered in the whole store: a block within this rank's
  // own is summed here; of one split between ranks, each sends its terms, and
  // every rank sums the block from them in order. Sent as (block, terms, values)
  // groups, a block's sum being one value.
  const auto [own_begin, own_end] = own_interactions();
  const int ranks = comm::ranks(), rank = comm::rank();
  // This rank's interactions in the whole store: [g0, g1).
  const std::size_t g0 = exchange::piece_begins(own_end - own_begin, rank, ranks)[rank];
  const std::size_t g1 = g0 + (own_end - own_begin);
  std::vector<double> groups;
  for (std::size_t b = g0 / kBlock; g1 > g0 && b <= (g1 - 1) / kBlock; ++b) {
    const std::size_t lo = std::max(g0, b * kBlock), hi = std::min(g1, (b + 1) * kBlock);
    const bool whole = lo == b * kBlock && hi == (b + 1) * kBlock;
    groups.push_back(static_cast<double>(b));
    groups.push_back(whole ? 0.0 : static_cast<double>(hi - lo));
    double acc = 0.0;
    for (std::size_t g = lo; g < hi; ++g) {
      const double t = term(own_begin + g - g0);
      if (whole) acc += t;
      else groups.push_back(t);
    }
    if (whole) groups.push_back(acc);
  }
  std::vector<std::size_t> begin;
  const std::vector<double> all = exchange::every_rank_pieces(groups, rank, ranks, begin);
  // The blocks in order (the ranks' groups in rank order are), each split one's
  // terms from consecutive ranks, summed from 0 as deterministic_sums does.
  double total = 0.0, block_sum = 0.0;
  std::size_t open = SIZE_MAX;  // the split block being summed
  for (std::size_t e = 0; e < all.size();) {
    const auto b = static_cast<std::size_t>(all[e]), m = static_cast<std::size_t>(all[e + 1]);
    if (open != SIZE_MAX && b != open) {
      total += block_sum;
      open = SIZE_MAX;
    }
    if (m == 0) {
      total += all[e + 2];
      e += 3;
      continue;
    }
    if (open == SIZE_MAX) {
      open = b;
      block_sum = 0.0;
    }
    for (std::size_t i = 0; i < m; ++i) block_sum += all[e + 2 + i];
    e += 2 + m;
  }
  if (open != SIZE_MAX) total += block_sum;
  return total;
}

void Simulation::start_shares(std::size_t n) {
  const int ranks = comm::ranks();
  if (ranks <= 1) return;
  // Before any interaction is held: whole blocks of kBlock DEs, about as many to
  // each rank. Each rank creates the links of its share and searches its first
  // list (initialise), or keeps those of a checkpoint (io/checkpoint.cpp);
  // assign_ranks then weighs the shares by their interactions, as at every build.
  rank_ = comm::rank();
  const std::size_t units = block_count(n);
  rank_des_.assign(ranks + 1, n);
  rank_des_[0] = 0;
  for (int r = 1; r < ranks; ++r) rank_des_[r] = std::min(n, units * r / ranks * kBlock);
  ranks_assigned_at_ = rebuild_count;
  store_is_local_ = true;
  ghost_count_ = 0;
}

void Simulation::forget_shares() {
  // A state read whole (a checkpoint) on every rank: the shares are set at the
  // next step, from the whole store (assign_ranks).
  rank_des_.clear();
  store_is_local_ = false;
  ghost_count_ = 0;
  ranks_assigned_at_ = -1;
  forces_shared_ = kinematics_shared_ = true;
}

void Simulation::assign_ranks() {
  const int ranks = comm::ranks();
  if (ranks <= 1) return;
  const std::size_t n = particles.size();
  const InteractionStore& s = interactions;
  // The shares, and the routes between them, are those of this build of the list.
  if (ranks_assigned_at_ == rebuild_count && ranks_current()) return;
  rank_ = comm::rank();
  // Whole blocks of kBlock DEs (the integration's sums, core/integrate.cpp; the
  // force loop's blocks divide them), each weighed by its interactions (as
  // `first`, and as a `second` the gather adds) and its DEs, shared out in order
  // so that each rank gets about the same weight. Counted from the whole store,
  // the same on every rank, or, after a build, by each rank over its own
  // interactions and summed: the same counts, so the same shares on every rank.
  const std::size_t units = block_count(n);
  const std::size_t force_block = force_block_size(n);
  std::vector<unsigned long long> work(units, 0);
  for (std::size_t k = ghost_count_; k < s.size(); ++k) {
    ++work[s.first[k] / kBlock];
    if (s.first[k] < s.second[k] / force_block * force_block) ++work[s.second[k] / kBlock];
  }
  if (store_is_local_) comm::sum_over_ranks(work);
  std::vector<double> before(units + 1, 0.0);
  for (std::size_t u = 0; u < units; ++u) {
    const std::size_t lo = u * kBlock, hi = std::min(n, lo + kBlock);
    before[u + 1] = before[u] + static_cast<double>(work[u]) + static_cast<double>(hi - lo);
  }
  const std::vector<std::size_t> old_shares = rank_des_;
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
  if (!store_is_local_) {
    localise_store();  // the whole store, the same on every rank: each keeps its part
    return;
  }
  move_own_interactions(old_shares);
  fetch_ghosts();
  fetch_new_kinematics(old_shares);
  set_layout();
}

void Simulation::localise_store() {
  // The whole store is up to date on every rank: this rank keeps the
  // interactions of its DEs as `first` and, before them in store order (their
  // `first` DEs come earlier), those of earlier ranks' DEs whose `second` it steps.
  InteractionStore& s = interactions;
  const std::size_t lo = rank_begin(), hi = rank_end();
  // In place (kept <= k: a forward copy), one array at a time, each then
  // shrunk: the store is never held twice.
  std::vector<std::uint8_t> kept(s.size());
  std::size_t ghosts = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::size_t i = s.first[k], j = s.second[k];
    const bool ghost = i < lo && j >= lo && j < hi;
    kept[k] = ghost || (i >= lo && i < hi);
    ghosts += ghost;
  }
  const auto compact = [&](auto& v) {
    std::size_t out = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (kept[k]) v[out++] = v[k];
    v.resize(out);
    v.shrink_to_fit();
  };
  s.for_each_array(compact);
  ghost_count_ = ghosts;
  store_is_local_ = true;
  set_layout();
}

void Simulation::keep_own_interactions() {
  // This rank's own interactions, [first_offset[begin], first_offset[end)) in
  // either layout, alone at the front; the rest goes (its owners keep it).
  InteractionStore& s = interactions;
  const std::size_t lo = s.first_offset[rank_begin()], hi = s.first_offset[rank_end()];
  const auto keep = [&](auto& v) {
    v.erase(v.begin() + static_cast<std::ptrdiff_t>(hi), v.end());
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo));
    if (v.capacity() > 2 * v.size()) v.shrink_to_fit();  // after a copy of the whole store
  };
  s.for_each_array(keep);
  ghost_count_ = 0;
  store_is_local_ = true;
}

void Simulation::move_own_interactions(const std::vector<std::size_t>& old_shares) {
  if (old_shares == rank_des_) return;  // no DE changed rank (the same on every rank)
  // This rank's own interactions are sorted by `first`: those of rank r's new
  // share are [cut[r], cut[r + 1]). Each goes whole (history, forces, moment)
  // to the rank that steps its `first` DE now; each rank's new own interactions
  // are the pieces it receives and keeps, in rank order (the old shares are in
  // DE order), which is store order.
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  InteractionStore& s = interactions;
  std::vector<std::size_t> cut(ranks + 1);
  for (int r = 0; r <= ranks; ++r)
    cut[r] = static_cast<std::size_t>(std::lower_bound(s.first.begin(), s.first.end(), rank_des_[r]) - s.first.begin());
  std::vector<std::size_t> sent(ranks);
  std::vector<InteractionRecord> out;
  for (int r = 0; r < ranks; ++r) {
    sent[r] = cut[r + 1] - cut[r];
    if (r != rank_)
      for (std::size_t k = cut[r]; k < cut[r + 1]; ++k) out.push_back(record_of(s, k));
  }
  std::vector<std::size_t> from;
  const std::vector<InteractionRecord> in = send_to_ranks(out, sent, rank_, ranks, from);
  // One array at a time, into one of the exact size (the store is never held
  // twice); its adjacency is built once the ghosts are in (set_layout).
  each_array_and_field(s, [&](auto& v, auto field) {
    std::remove_reference_t<decltype(v)> joined;
    joined.reserve(in.size() + cut[rank_ + 1] - cut[rank_]);
    for (int q = 0; q < ranks; ++q) {
      if (q == rank_)
        joined.insert(joined.end(), v.begin() + static_cast<std::ptrdiff_t>(cut[q]),
                      v.begin() + static_cast<std::ptrdiff_t>(cut[q + 1]));
      else
        for (std::size_t e = from[q]; e < from[q + 1]; ++e) joined.push_back(in[e].*field);
    }
    v.swap(joined);
  });
}

void Simulation::fetch_ghosts() {
  // Each rank sends each later rank, in store order, its own interactions whose
  // `second` that rank steps; each rank puts those it receives, from the earlier
  // ranks in rank order (store order), before its own.
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  InteractionStore& s = interactions;
  std::vector<std::vector<Index>> to(ranks);
  for (std::size_t k = 0; k < s.size(); ++k)
    if (const int r = rank_of(s.second[k]); r != rank_) to[r].push_back(static_cast<Index>(k));
  std::vector<std::size_t> sent(ranks);
  std::vector<InteractionRecord> out;
  for (int r = 0; r < ranks; ++r) {
    sent[r] = to[r].size();
    for (const Index k : to[r]) out.push_back(record_of(s, k));
  }
  std::vector<std::size_t> from;
  const std::vector<InteractionRecord> in = send_to_ranks(out, sent, rank_, ranks, from);
  // One array at a time, into one of the exact size (an insert at the front
  // would leave up to as much again of growth slack, held through the steps).
  each_array_and_field(s, [&](auto& v, auto field) {
    std::remove_reference_t<decltype(v)> joined;
    joined.reserve(in.size() + v.size());
    for (const InteractionRecord& r : in) joined.push_back(r.*field);
    joined.insert(joined.end(), v.begin(), v.end());
    v.swap(joined);
  });
  ghost_count_ = in.size();
}

void Simulation::set_layout() {
  const std::size_t n = particles.size();
  interactions.build_adjacency(n, force_block_size(n));
  apart_wake_.assign(interactions.size(), 0);  // (all awake: the same results)
  set_routes();
}

void Simulation::set_routes() {
  const InteractionStore& s = interactions;
  // The border: the interactions between this rank's DEs and another's. Since
  // first < second, the rank that steps one (it steps `first`) comes before
  // the rank whose gather reads it (it steps `second`, and holds it as a ghost).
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
  // stays with its rank.
  send_interaction_state(border_interactions_);
  forces_shared_ = false;  // the gather is still to come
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

void Simulation::gather_des() {
  if (!ranks_current()) return;  // (every rank holds every DE up to date)
  // Each rank's own DEs into rank 0; the others keep theirs (what they write goes
  // to their private folder, docs/parallel.md). The interactions stay with their
  // ranks.
  ParticleStore& P = particles;
  const std::size_t own = rank_ == 0 ? 0 : rank_des_[rank_];  // (rank 0's piece is in place)
  const auto gather = [&](auto& v) { comm::gather_pieces(v.data() + own, sizeof(v[0]), rank_des_); };
  gather(P.position);
  gather(P.velocity);
  gather(P.angular_velocity);
  gather(P.force);
  gather(P.torque);
}

}  // namespace demcrete
