// What the ranks of a run exchange (docs/parallel.md), shared by the step's
// exchanges (core/decomposition.cpp) and a build's (core/ghost_layer.cpp).
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

#include "core/comm.hpp"
#include "core/vec.hpp"

namespace demcrete::exchange {

// What the step reads of another rank's DE.
struct BorderDe {
  Vec3 position, velocity, angular_velocity;
};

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

// Where each rank's piece starts in the array of every rank's pieces in rank
// order (ranks + 1 entries), from this rank's count: one reduction.
inline std::vector<std::size_t> piece_begins(std::size_t count, int rank, int ranks) {
  std::vector<unsigned long long> counts(ranks, 0);
  counts[rank] = count;
  comm::sum_over_ranks(counts);
  std::vector<std::size_t> begin(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r) begin[r + 1] = begin[r] + static_cast<std::size_t>(counts[r]);
  return begin;
}

// Every rank's `own`, in rank order, to every rank (T holds no pointers);
// `begin` gets where each rank's piece starts.
template <class T>
std::vector<T> every_rank_pieces(const std::vector<T>& own, int rank, int ranks, std::vector<std::size_t>& begin) {
  begin = piece_begins(own.size(), rank, ranks);
  std::vector<T> every(begin[ranks]);
  std::copy(own.begin(), own.end(), every.begin() + static_cast<std::ptrdiff_t>(begin[rank]));
  comm::share_pieces(every, begin);
  return every;
}

}  // namespace demcrete::exchange
