// A run on several MPI ranks (docs/parallel.md): every rank holds every DE;
// each steps its own share of them, a contiguous run of whole blocks in the DEs'
// spatial order (a piece of the slab), and holds the interactions of its DEs
// (as `first`) and its ghosts (those of earlier ranks' DEs whose `second` it
// steps). After each phase the ranks share what the others read of it: the
// interactions and DEs at the borders of the shares. A DE's sums are taken by
// one rank in the order one rank takes them, so the results are the same bits
// on any number of ranks. With one rank nothing here does anything.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <utility>

#include "contact/neighbour_search.hpp"
#include "core/comm.hpp"
#include "core/error.hpp"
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

void put(InteractionStore& s, const InteractionRecord& r) {
  s.first.push_back(r.first);
  s.second.push_back(r.second);
  s.history.push_back(r.history);
  s.normal_force.push_back(r.normal_force);
  s.shear_force.push_back(r.shear);
  s.moment.push_back(r.moment);
}

// Records between ranks: this rank's `out` holds those it sends, to each other
// rank in rank order, sent[r] to rank r. It receives from each other rank, in
// rank order, into the result, rank q's piece at [from[q], from[q + 1]). (Every
// rank learns the whole table of counts first: one reduction; `total`, if
// given, gets the records sent over all ranks.)
template <class Record>
std::vector<Record> send_to_ranks(const std::vector<Record>& out, const std::vector<std::size_t>& sent, int rank,
                                  int ranks, std::vector<std::size_t>& from, std::size_t* total = nullptr) {
  std::vector<unsigned long long> counts(static_cast<std::size_t>(ranks) * ranks, 0);  // [q * ranks + r]: q to r
  for (int r = 0; r < ranks; ++r) counts[static_cast<std::size_t>(rank) * ranks + r] = r == rank ? 0 : sent[r];
  comm::sum_over_ranks(counts);
  const auto count = [&](int q, int r) {
    return static_cast<std::size_t>(counts[static_cast<std::size_t>(q) * ranks + r]);
  };
  if (total) {
    *total = 0;
    for (const unsigned long long c : counts) *total += static_cast<std::size_t>(c);
  }
  std::vector<int> send_peer, recv_peer;
  std::vector<std::size_t> send_begin(1, 0), recv_begin(1, 0);
  from.assign(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) {
    from[r + 1] = from[r];
    if (r == rank) continue;
    if (count(rank, r) > 0) {
      send_peer.push_back(r);
      send_begin.push_back(send_begin.back() + count(rank, r));
    }
    if (count(r, rank) > 0) {
      recv_peer.push_back(r);
      recv_begin.push_back(recv_begin.back() + count(r, rank));
      from[r + 1] += count(r, rank);
    }
  }
  std::vector<Record> in(recv_begin.back());
  comm::exchange(send_peer, send_begin, out.data(), recv_peer, recv_begin, in.data(), sizeof(Record));
  return in;
}

// A DE's kinematics with its index, sent at a build.
struct IndexedDe {
  Index de;
  BorderDe kinematics;
};

// The cells of the ghost layer: cubes of the largest reach of a pair, indexed
// by their integer coordinates, clamped to +-2^20 (clamping keeps neighbours
// neighbours: a DE flown far away shares a cell with others there, which only
// sends it where it is not needed).
constexpr long kCellLimit = 1L << 20;

std::uint64_t cell_key(long i, long j, long k) {
  return (static_cast<std::uint64_t>(i + kCellLimit) << 42) | (static_cast<std::uint64_t>(j + kCellLimit) << 21) |
         static_cast<std::uint64_t>(k + kCellLimit);
}

long cell_coordinate(double x, double edge) {
  return std::clamp(static_cast<long>(std::floor(x / edge)), -kCellLimit, kCellLimit - 1);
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
  store_gathered_ = false;  // a step: rank 0 keeps its part again, below
  // The shares, and the routes between them, are those of this build of the list.
  if (ranks_assigned_at_ == rebuild_count && ranks_current()) {
    if (!store_is_local_) localise_store(false);  // rank 0 after share_state
    return;
  }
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
    localise_store(true);  // the whole store, the same on every rank: each keeps its part
    return;
  }
  move_own_interactions(old_shares);
  fetch_ghosts();
  fetch_new_kinematics(old_shares);
  set_layout(true);
}

void Simulation::localise_store(bool every_rank) {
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
  set_layout(every_rank);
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
  InteractionStore next;
  next.reserve(in.size() + cut[rank_ + 1] - cut[rank_]);
  for (int q = 0; q < ranks; ++q) {
    if (q == rank_)
      for (std::size_t k = cut[rank_]; k < cut[rank_ + 1]; ++k) put(next, record_of(s, k));
    else
      for (std::size_t e = from[q]; e < from[q + 1]; ++e) put(next, in[e]);
  }
  std::swap(s, next);  // (its adjacency is built once the ghosts are in: set_layout)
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
  const auto before = [&](auto& v, auto&& field) {
    std::remove_reference_t<decltype(v)> ghosts;
    ghosts.reserve(in.size());
    for (const InteractionRecord& r : in) ghosts.push_back(field(r));
    v.insert(v.begin(), ghosts.begin(), ghosts.end());
  };
  before(s.first, [](const InteractionRecord& r) { return r.first; });
  before(s.second, [](const InteractionRecord& r) { return r.second; });
  before(s.history, [](const InteractionRecord& r) { return r.history; });
  before(s.normal_force, [](const InteractionRecord& r) { return r.normal_force; });
  before(s.shear_force, [](const InteractionRecord& r) { return r.shear; });
  before(s.moment, [](const InteractionRecord& r) { return r.moment; });
  ghost_count_ = in.size();
}

void Simulation::set_layout(bool every_rank) {
  const std::size_t n = particles.size();
  interactions.build_adjacency(n, force_block_size(n));
  apart_wake_.assign(interactions.size(), 0);  // (all awake: the same results)
  set_routes(every_rank);
}

void Simulation::set_routes(bool every_rank) {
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
  // What a step sends, over all ranks (summary.json): counted when every rank
  // sets its routes (rank 0 alone sets them again after share_state, the same).
  if (!every_rank) return;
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
  // Each rank searches the pairs whose `first` is in its share, which it merges
  // with its own interactions, among the DEs it holds up to date: its own and
  // the ghost layer. Every partner of its DEs is among them, so the pairs are
  // those of a search over every DE, in the same order (the DEs keep their order).
  const std::vector<Index> de = share_ghost_layer();
  const ParticleStore& P = particles;
  std::vector<Vec3> position(de.size());
  std::vector<double> radius(de.size());
  for (std::size_t e = 0; e < de.size(); ++e) {
    position[e] = P.position[de[e]];
    radius[e] = P.radius[de[e]];
  }
  const auto at = [&](std::size_t p) {
    return static_cast<std::size_t>(std::lower_bound(de.begin(), de.end(), p) - de.begin());
  };
  find_pairs(position, radius, 1.0, skin_, pair_buffer_, at(rank_begin()), at(rank_end()));
  for (CandidatePair& c : pair_buffer_) {
    c.first = de[c.first];
    c.second = de[c.second];
  }
}

std::vector<Index> Simulation::share_ghost_layer() {
  // At a build, this rank holds up to date its own DEs and those it read in the
  // last step (the route border_des_). It receives from the other ranks those of
  // their DEs that lie in its cells or next to them, cells of the largest reach
  // of a pair (2 R_max + skin): every DE that can pair with one of its own.
  // Which cells each rank holds: one copy of every rank's list of cells.
  ParticleStore& P = particles;
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  const std::size_t n = P.size(), lo = rank_begin(), hi = rank_end();
  // A position that is not finite has no cell: every rank stops at the same
  // point, as every rank's search over every DE did.
  int not_finite = 0;
  for (std::size_t p = lo; p < hi && !not_finite; ++p) not_finite = !P.position[p].allFinite();
  if (comm::max_over_ranks(not_finite) != 0) throw DivergedError("a DE position is not finite (neighbour search)");
  // (A little over the reach, so that no rounding of x / edge puts two DEs
  // within reach of each other two cells apart.)
  const double edge = (2.0 * *std::max_element(P.radius.begin(), P.radius.end()) + skin_) * (1.0 + 1e-9);
  // This rank's cells and, for each of its DEs, its cell's number; their box,
  // widened by a cell: the other ranks' cells next to one of this rank's lie in
  // it. Cells are looked up in a table over the box, or by a binary search in
  // the sorted list where a DE flown far away makes the box too large for one.
  using Cell = std::array<long, 3>;
  std::vector<Cell> own(hi - lo);
  Cell box_lo = {kCellLimit, kCellLimit, kCellLimit}, box_hi = {-kCellLimit, -kCellLimit, -kCellLimit};
  for (std::size_t p = lo; p < hi; ++p) {
    for (int a = 0; a < 3; ++a) {
      own[p - lo][a] = cell_coordinate(P.position[p][a], edge);
      box_lo[a] = std::min(box_lo[a], own[p - lo][a] - 1);
      box_hi[a] = std::max(box_hi[a], own[p - lo][a] + 1);
    }
  }
  double volume = 1.0;
  for (int a = 0; a < 3; ++a) volume *= static_cast<double>(std::max(0L, box_hi[a] - box_lo[a] + 1));
  // (DEMCRETE_TEST_CELL_LIST=1, for the tests: the binary search always, which
  // must change no bit.)
  static const bool list_for_tests = [] {
    const char* v = std::getenv("DEMCRETE_TEST_CELL_LIST");
    return v && std::string(v) == "1";
  }();
  const bool table = !list_for_tests && volume <= 64.0 * static_cast<double>(hi - lo) + 4096.0;
  const auto in_box = [&](const Cell& c) {  // (and a cell: the box may reach a cell beyond the clamp)
    for (int a = 0; a < 3; ++a)
      if (c[a] < box_lo[a] || c[a] > box_hi[a] || c[a] < -kCellLimit || c[a] >= kCellLimit) return false;
    return true;
  };
  const auto place = [&](const Cell& c) {
    return static_cast<std::size_t>(((c[2] - box_lo[2]) * (box_hi[1] - box_lo[1] + 1) + (c[1] - box_lo[1])) *
                                        (box_hi[0] - box_lo[0] + 1) +
                                    (c[0] - box_lo[0]));
  };
  const auto key_of = [](const Cell& c) { return cell_key(c[0], c[1], c[2]); };
  std::vector<std::uint64_t> cells;  // this rank's cells
  std::vector<std::int32_t> slot;    // the table: each place's number in `cells`, or -1
  std::vector<std::uint32_t> own_cell(hi - lo);
  if (table) {
    slot.assign(static_cast<std::size_t>(volume), -1);
    for (std::size_t e = 0; e < own.size(); ++e) {
      std::int32_t& u = slot[place(own[e])];
      if (u < 0) {
        u = static_cast<std::int32_t>(cells.size());
        cells.push_back(key_of(own[e]));
      }
      own_cell[e] = static_cast<std::uint32_t>(u);
    }
  } else {
    for (const Cell& c : own) cells.push_back(key_of(c));
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    for (std::size_t e = 0; e < own.size(); ++e)
      own_cell[e] = static_cast<std::uint32_t>(std::lower_bound(cells.begin(), cells.end(), key_of(own[e])) -
                                               cells.begin());
  }
  const auto number = [&](const Cell& c) -> long {  // c's number in `cells`, or -1
    if (!in_box(c)) return -1;
    if (table) return slot[place(c)];
    const std::uint64_t key = key_of(c);
    const auto it = std::lower_bound(cells.begin(), cells.end(), key);
    return it != cells.end() && *it == key ? it - cells.begin() : -1;
  };
  // Every rank's cells to every rank.
  std::vector<unsigned long long> counts(ranks, 0);
  counts[rank_] = cells.size();
  comm::sum_over_ranks(counts);
  std::vector<std::size_t> begin(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) begin[r + 1] = begin[r] + counts[r];
  std::vector<std::uint64_t> every(begin[ranks]);
  std::copy(cells.begin(), cells.end(), every.begin() + static_cast<std::ptrdiff_t>(begin[rank_]));
  comm::share_pieces(every, begin);
  // For each of this rank's cells, in increasing order, the other ranks with a
  // DE in it or next to it.
  const auto coordinate = [](std::uint64_t key, int shift) {
    return static_cast<long>((key >> shift) & ((std::uint64_t(1) << 21) - 1)) - kCellLimit;
  };
  std::vector<std::vector<int>> readers(cells.size());
  for (int r = 0; r < ranks; ++r) {
    if (r == rank_) continue;
    for (std::size_t e = begin[r]; e < begin[r + 1]; ++e) {
      const Cell c = {coordinate(every[e], 42), coordinate(every[e], 21), coordinate(every[e], 0)};
      if (!in_box(c)) continue;
      for (long i = c[0] - 1; i <= c[0] + 1; ++i)
        for (long j = c[1] - 1; j <= c[1] + 1; ++j)
          for (long k = c[2] - 1; k <= c[2] + 1; ++k)
            if (const long u = number({i, j, k}); u >= 0 && (readers[u].empty() || readers[u].back() != r))
              readers[u].push_back(r);
    }
  }
  std::vector<std::uint64_t>().swap(every);
  std::vector<std::vector<Index>> to(ranks);
  for (std::size_t p = lo; p < hi; ++p)
    for (const int q : readers[own_cell[p - lo]]) to[q].push_back(static_cast<Index>(p));
  std::vector<std::size_t> sent(ranks);
  std::vector<IndexedDe> out;
  for (int r = 0; r < ranks; ++r) {
    sent[r] = to[r].size();
    for (const Index p : to[r]) out.push_back({p, {P.position[p], P.velocity[p], P.angular_velocity[p]}});
  }
  std::vector<std::size_t> from;
  std::size_t records = 0;
  const std::vector<IndexedDe> in = send_to_ranks(out, sent, rank_, ranks, from, &records);
  std::vector<Index> fresh;  // the DEs up to date here, in increasing order
  fresh.reserve(hi - lo + border_des_.recv_item.size() + in.size());
  for (std::size_t p = lo; p < hi; ++p) fresh.push_back(static_cast<Index>(p));
  fresh.insert(fresh.end(), border_des_.recv_item.begin(), border_des_.recv_item.end());
  for (const IndexedDe& d : in) {
    P.position[d.de] = d.kinematics.position;
    P.velocity[d.de] = d.kinematics.velocity;
    P.angular_velocity[d.de] = d.kinematics.angular_velocity;
    fresh.push_back(d.de);
  }
  std::sort(fresh.begin(), fresh.end());
  fresh.erase(std::unique(fresh.begin(), fresh.end()), fresh.end());
  fresh_.assign(n, 0);
  for (const Index p : fresh) fresh_[p] = 1;
  build_de_records_ += records;
  build_cell_records_ += begin[ranks];
  ++builds_by_share_;
  return fresh;
}

void Simulation::fetch_new_kinematics(const std::vector<std::size_t>& old_shares) {
  // After the shares and the store changed: the DEs this rank steps now and the
  // ends of the interactions it holds, from the ranks that stepped them, for
  // those it does not hold up to date (the ghost layer gave it most).
  ParticleStore& P = particles;
  const InteractionStore& s = interactions;
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  std::vector<std::vector<Index>> want(ranks);
  const auto need = [&](Index p) {
    if (fresh_[p]) return;
    fresh_[p] = 1;
    const auto r = std::upper_bound(old_shares.begin(), old_shares.end(), static_cast<std::size_t>(p)) -
                   old_shares.begin() - 1;
    want[r].push_back(p);
  };
  for (std::size_t p = rank_begin(); p < rank_end(); ++p) need(static_cast<Index>(p));
  for (std::size_t k = 0; k < s.size(); ++k) {
    need(s.first[k]);
    need(s.second[k]);
  }
  std::vector<std::size_t> sent(ranks);
  std::vector<Index> asked;
  std::vector<int> recv_peer;
  std::vector<std::size_t> recv_begin(1, 0);
  for (int r = 0; r < ranks; ++r) {
    std::sort(want[r].begin(), want[r].end());
    sent[r] = want[r].size();
    asked.insert(asked.end(), want[r].begin(), want[r].end());
    if (!want[r].empty()) {
      recv_peer.push_back(r);
      recv_begin.push_back(asked.size());
    }
  }
  std::vector<std::size_t> from;
  std::size_t records = 0;
  const std::vector<Index> asked_here = send_to_ranks(asked, sent, rank_, ranks, from, &records);
  std::vector<BorderDe> answer(asked_here.size());
  for (std::size_t e = 0; e < asked_here.size(); ++e) {
    const Index p = asked_here[e];
    answer[e] = {P.position[p], P.velocity[p], P.angular_velocity[p]};
  }
  std::vector<int> send_peer;
  std::vector<std::size_t> send_begin(1, 0);
  for (int r = 0; r < ranks; ++r)
    if (from[r + 1] > from[r]) {
      send_peer.push_back(r);
      send_begin.push_back(from[r + 1]);
    }
  std::vector<BorderDe> got(asked.size());
  comm::exchange(send_peer, send_begin, answer.data(), recv_peer, recv_begin, got.data(), sizeof(BorderDe));
  for (std::size_t e = 0; e < asked.size(); ++e) {
    P.position[asked[e]] = got[e].position;
    P.velocity[asked[e]] = got[e].velocity;
    P.angular_velocity[asked[e]] = got[e].angular_velocity;
  }
  std::vector<std::uint8_t>().swap(fresh_);
  build_de_records_ += records;
}

void Simulation::gather_body_contacts(std::vector<BodyContact>& contacts) {
  // Each rank has listed the contacts of its DEs, by (body, DE): every rank's
  // list to every rank, in rank order, then ordered by body alone (stably: the
  // shares are in DE order), which is the list of every DE, by (body, DE).
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  std::vector<unsigned long long> counts(ranks, 0);
  counts[rank_] = contacts.size();
  comm::sum_over_ranks(counts);
  std::vector<std::size_t> begin(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) begin[r + 1] = begin[r] + counts[r];
  std::vector<BodyContact> every(begin[ranks]);
  std::copy(contacts.begin(), contacts.end(), every.begin() + static_cast<std::ptrdiff_t>(begin[rank_]));
  comm::share_pieces(every, begin);
  std::stable_sort(every.begin(), every.end(),
                   [](const BodyContact& a, const BodyContact& b) { return a.body < b.body; });
  contacts = std::move(every);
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

void Simulation::share_state() {
  if (rank_des_.empty()) return;
  share_des();
  // (The same answer on every rank: the whole store on every rank before the
  // first step, or at rank 0 since this step's first call.)
  if (!store_is_local_ || store_gathered_) return;
  // Every rank's own interactions, in rank order, into rank 0, which writes the
  // files: the whole store, in store order. The others keep their part (what
  // they write goes to their private folder, docs/parallel.md).
  const int ranks = static_cast<int>(rank_des_.size()) - 1;
  InteractionStore& s = interactions;
  std::vector<unsigned long long> counts(ranks, 0);
  counts[rank_] = s.size() - ghost_count_;
  comm::sum_over_ranks(counts);
  std::vector<std::size_t> begin(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) begin[r + 1] = begin[r] + counts[r];
  const bool writer = rank_ == 0;
  const auto whole = [&](auto& v) {
    if (!writer) {
      comm::gather_pieces(v.data() + ghost_count_, sizeof(v[0]), begin);
      return;
    }
    v.resize(begin[ranks]);  // (rank 0 has no ghosts: its piece is in place)
    comm::gather_pieces(v, begin);
  };
  s.for_each_array(whole);
  store_gathered_ = true;
  if (!writer) return;
  store_is_local_ = false;  // until the next step keeps rank 0's part (assign_ranks)
  const std::size_t n = particles.size();
  s.build_adjacency(n, force_block_size(n));
  apart_wake_.assign(s.size(), 0);
}

}  // namespace demcrete
