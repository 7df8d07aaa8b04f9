// A memory order that follows space: DEs close together get close indices, so
// that the force loop, which runs over each DE's interactions, finds the
// partners' data in the caches. Builders that produce DEs in another
// order (the packing sorts them by radius, largest first) apply it.
#pragma once
#include <cstddef>
#include <vector>

#include "core/vec.hpp"

namespace demcrete {

// The permutation that sorts the points along a Morton (Z-order) curve of cubic
// cells of the given edge: order[k] is the index of the point that goes to
// position k. Points in the same cell keep their relative order; the result
// depends only on the points and the edge (no threads, no ties left open).
std::vector<std::size_t> morton_order(const std::vector<Vec3>& points, double cell_m);

// values rearranged by an order such as morton_order's: result[k] = values[order[k]].
template <class T>
std::vector<T> permuted(const std::vector<T>& values, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::size_t k : order) out.push_back(values[k]);
  return out;
}

}  // namespace demcrete
