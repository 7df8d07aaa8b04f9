// A build of the neighbour list on several MPI ranks (docs/parallel.md): each
// rank receives the ghost layer of its share (the other ranks' DEs near its
// own), searches its pairs among the DEs it holds up to date, lists the wall and
// missile contacts of its own DEs for every rank, and, once the shares have
// moved, asks the DEs' old ranks for the kinematics it still lacks. The pairs
// and the lists are those of one rank's build, in the same order.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>

#include "contact/neighbour_search.hpp"
#include "core/comm.hpp"
#include "core/decomposition_exchange.hpp"
#include "core/error.hpp"
#include "core/simulation.hpp"

namespace demcrete {

namespace {

using exchange::BorderDe;
using exchange::every_rank_pieces;
using exchange::send_to_ranks;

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
  std::vector<std::size_t> begin;
  std::vector<std::uint64_t> every = every_rank_pieces(cells, rank_, ranks, begin);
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
  std::vector<std::size_t> begin;
  std::vector<BodyContact> every = every_rank_pieces(contacts, rank_, ranks, begin);
  std::stable_sort(every.begin(), every.end(),
                   [](const BodyContact& a, const BodyContact& b) { return a.body < b.body; });
  contacts = std::move(every);
}

}  // namespace demcrete
