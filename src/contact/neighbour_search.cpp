#include "contact/neighbour_search.hpp"

#include "core/error.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace demcrete {

namespace {

struct Grid {
  Vec3 origin;
  double cell = 1.0;
  long nx = 1, ny = 1, nz = 1;
  std::vector<Index> cell_start;  // size n_cells + 1
  std::vector<Index> members;     // particle indices, grouped by cell, increasing within a cell

  long cell_coord(double x, double o, long n) const {
    const long c = static_cast<long>(std::floor((x - o) / cell));
    return std::clamp(c, 0L, n - 1);
  }
  long cell_of(const Vec3& x) const {
    const long i = cell_coord(x.x(), origin.x(), nx);
    const long j = cell_coord(x.y(), origin.y(), ny);
    const long k = cell_coord(x.z(), origin.z(), nz);
    return (k * ny + j) * nx + i;
  }
};

void build_grid(const std::vector<Vec3>& position, double cell_edge, Grid& g) {
  const std::size_t n = position.size();
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& x : position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  // A NaN or infinite position (a diverged run) has no cell: stop here rather
  // than loop below for ever; the run loop reports the DE.
  if (!(hi - lo).allFinite() && n > 0)
    throw DivergedError("a DE position is not finite (neighbour search)");
  // Keep the number of cells O(N) even when a few DEs fly far away: grow the
  // cell edge (correctness only needs edge >= range).
  double cell = cell_edge;
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    const Vec3 extent = (hi - lo) / cell;
    const double cells = (std::floor(extent.x()) + 1) * (std::floor(extent.y()) + 1) * (std::floor(extent.z()) + 1);
    if (cells <= max_cells) break;
    cell *= 1.25;
  }
  g.origin = lo;
  g.cell = cell;
  g.nx = static_cast<long>(std::floor((hi.x() - lo.x()) / cell)) + 1;
  g.ny = static_cast<long>(std::floor((hi.y() - lo.y()) / cell)) + 1;
  g.nz = static_cast<long>(std::floor((hi.z() - lo.z()) / cell)) + 1;
  const std::size_t n_cells = static_cast<std::size_t>(g.nx * g.ny * g.nz);
  // Counting sort of the particles by cell: stable, so increasing index within a cell.
  std::vector<Index> cell_of(n);
  g.cell_start.assign(n_cells + 1, 0);
  for (std::size_t p = 0; p < n; ++p) {
    cell_of[p] = static_cast<Index>(g.cell_of(position[p]));
    ++g.cell_start[cell_of[p] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.members.resize(n);
  std::vector<Index> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  for (std::size_t p = 0; p < n; ++p) g.members[fill[cell_of[p]]++] = static_cast<Index>(p);
}

}  // namespace

void find_pairs(const std::vector<Vec3>& position, const std::vector<double>& radius, double range_factor,
                double margin, std::vector<CandidatePair>& pairs) {
  find_pairs(position, radius, range_factor, margin, pairs, 0, position.size());
}

void find_pairs(const std::vector<Vec3>& position, const std::vector<double>& radius, double range_factor,
                double margin, std::vector<CandidatePair>& pairs, std::size_t first_begin, std::size_t first_end) {
  pairs.clear();
  const std::size_t n = position.size();
  first_end = std::min(first_end, n);
  if (n < 2 || first_begin >= first_end) return;
  const double r_max = *std::max_element(radius.begin(), radius.end());
  Grid g;
  build_grid(position, range_factor * 2.0 * r_max + margin, g);

  // Each thread takes a contiguous block of first indices; blocks are joined in
  // order, and each DE's partners are sorted: the result does not depend on the
  // thread count.
  std::vector<std::vector<CandidatePair>> per_thread;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads();
    const int tid = omp_get_thread_num();
#pragma omp single
    per_thread.resize(nt);
    std::vector<CandidatePair>& out = per_thread[tid];
    const std::size_t span = first_end - first_begin;
    const std::size_t begin = first_begin + span * tid / nt, end = first_begin + span * (tid + 1) / nt;
    std::vector<Index> partners;
    for (std::size_t i = begin; i < end; ++i) {
      partners.clear();
      const Vec3& xi = position[i];
      const double ri = radius[i];
      // Every partner lies within i's largest reach (its radius with the
      // largest one), at most a cell edge: only the cells that this box
      // overlaps, which for a small DE are often fewer than 27 (floor and the
      // clamp are monotonic, so a partner's cell is always among them).
      const double reach_i = range_factor * (ri + r_max) + margin;
      const long i0 = g.cell_coord(xi.x() - reach_i, g.origin.x(), g.nx);
      const long i1 = g.cell_coord(xi.x() + reach_i, g.origin.x(), g.nx);
      const long j0 = g.cell_coord(xi.y() - reach_i, g.origin.y(), g.ny);
      const long j1 = g.cell_coord(xi.y() + reach_i, g.origin.y(), g.ny);
      const long k0 = g.cell_coord(xi.z() - reach_i, g.origin.z(), g.nz);
      const long k1 = g.cell_coord(xi.z() + reach_i, g.origin.z(), g.nz);
      for (long k = k0; k <= k1; ++k)
        for (long j = j0; j <= j1; ++j)
          for (long ii = i0; ii <= i1; ++ii) {
            const long c = (k * g.ny + j) * g.nx + ii;
            for (Index m = g.cell_start[c]; m < g.cell_start[c + 1]; ++m) {
              const Index p = g.members[m];
              if (p <= i) continue;
              const double reach = range_factor * (ri + radius[p]) + margin;
              if ((position[p] - xi).squaredNorm() <= reach * reach) partners.push_back(p);
            }
          }
      std::sort(partners.begin(), partners.end());
      for (Index p : partners) out.push_back({static_cast<Index>(i), p});
    }
  }
  std::size_t total = 0;
  for (const auto& v : per_thread) total += v.size();
  pairs.reserve(total);
  for (const auto& v : per_thread) pairs.insert(pairs.end(), v.begin(), v.end());
}

void find_pairs_brute_force(const std::vector<Vec3>& position, const std::vector<double>& radius,
                            double range_factor, double margin, std::vector<CandidatePair>& pairs) {
  pairs.clear();
  for (std::size_t i = 0; i < position.size(); ++i)
    for (std::size_t j = i + 1; j < position.size(); ++j) {
      const double reach = range_factor * (radius[i] + radius[j]) + margin;
      if ((position[j] - position[i]).squaredNorm() <= reach * reach)
        pairs.push_back({static_cast<Index>(i), static_cast<Index>(j)});
    }
}

}  // namespace demcrete
