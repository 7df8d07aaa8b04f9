// Deterministic parallel helpers: work is split into fixed blocks whose size
// does not depend on the thread count, and partial results are combined in
// block order, so sums come out bit-identical with 1 or N threads.
#pragma once
#include <omp.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace demcrete {

inline constexpr std::size_t kBlock = 2048;

inline std::size_t block_count(std::size_t n, std::size_t block = kBlock) { return (n + block - 1) / block; }

// Runs fn(begin, end, block_index) over fixed blocks of `block` items of [0, n),
// in parallel; contiguous runs of blocks per thread (static schedule).
template <class Fn>
void for_blocks(std::size_t n, std::size_t block, Fn&& fn) {
  const long nb = static_cast<long>(block_count(n, block));
#pragma omp parallel for schedule(static)
  for (long b = 0; b < nb; ++b) {
    const std::size_t begin = static_cast<std::size_t>(b) * block;
    fn(begin, std::min(n, begin + block), static_cast<std::size_t>(b));
  }
}

// The same over blocks [first, last) only (a rank's share of the DEs, core/comm.hpp).
template <class Fn>
void for_blocks(std::size_t n, std::size_t block, std::size_t first, std::size_t last, Fn&& fn) {
  const long nb = static_cast<long>(std::min(last, block_count(n, block)));
#pragma omp parallel for schedule(static)
  for (long b = static_cast<long>(first); b < nb; ++b) {
    const std::size_t begin = static_cast<std::size_t>(b) * block;
    fn(begin, std::min(n, begin + block), static_cast<std::size_t>(b));
  }
}

// As for_blocks, but each thread takes one contiguous run of blocks of about
// equal cost, cost[b] being the seconds block b took the last time (updated
// here): the runs follow where an impact makes the law expensive (contacts,
// damaged links). Only which thread runs a block depends on the timings, never
// what a block computes, so results do not depend on the thread count. A cost
// of the wrong size (first call, new DE count) starts from the work of the
// items: item i costs (work_prefix[i+1] - work_prefix[i]) + 1, work_prefix of
// size n + 1 and non-decreasing (e.g. a CSR offset array: the interactions of
// each DE). Only blocks [first, last) are run (a rank's share, core/comm.hpp).
template <class Offset, class Fn>
void for_blocks_timed(std::size_t n, std::size_t block, const std::vector<Offset>& work_prefix,
                      std::vector<double>& cost, Fn&& fn, std::size_t first = 0,
                      std::size_t last = static_cast<std::size_t>(-1)) {
  const std::size_t nb = block_count(n, block);
  first = std::min(first, nb);
  last = std::clamp(last, first, nb);
  if (cost.size() != nb) {
    cost.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const std::size_t lo = b * block, hi = std::min(n, lo + block);
      cost[b] = static_cast<double>(work_prefix[hi] - work_prefix[lo] + (hi - lo));
    }
  }
  const std::size_t count = last - first;
  std::vector<double> before(count + 1, 0.0);  // cumulative cost before block first + b
  for (std::size_t b = 0; b < count; ++b) before[b + 1] = before[b] + cost[first + b];
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), thread = omp_get_thread_num();
    // First block whose cumulative cost reaches thread t's share (t = threads: last).
    auto first_block = [&](int t) -> std::size_t {
      if (t >= threads) return last;
      const double target = before[count] * t / threads;
      return first + static_cast<std::size_t>(std::lower_bound(before.begin(), before.begin() + count, target) -
                                              before.begin());
    };
    const std::size_t stop = first_block(thread + 1);
    for (std::size_t b = first_block(thread); b < stop; ++b) {
      const double start = omp_get_wtime();
      const std::size_t begin = b * block;
      fn(begin, std::min(n, begin + block), b);
      cost[b] = std::max(omp_get_wtime() - start, 1e-9);
    }
  }
}

template <class Fn>
void for_blocks(std::size_t n, Fn&& fn) {
  for_blocks(n, kBlock, std::forward<Fn>(fn));
}

// Sums K quantities over [0, n): term(i, acc) adds into acc[0..K).
template <std::size_t K, class Term>
std::array<double, K> deterministic_sums(std::size_t n, Term&& term) {
  std::vector<std::array<double, K>> partial(block_count(n));
  for_blocks(n, [&](std::size_t begin, std::size_t end, std::size_t b) {
    std::array<double, K> acc{};
    for (std::size_t i = begin; i < end; ++i) term(i, acc);
    partial[b] = acc;
  });
  std::array<double, K> total{};
  for (const auto& p : partial)
    for (std::size_t k = 0; k < K; ++k) total[k] += p[k];
  return total;
}

}  // namespace demcrete
