// Deterministic parallel helpers: work is split into fixed blocks whose size
// does not depend on the thread count, and partial results are combined in
// block order, so sums come out bit-identical with 1 or N threads.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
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
