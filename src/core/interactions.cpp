#include "core/interactions.hpp"

#include <cassert>

namespace demcrete {

void InteractionStore::clear() {
  for_each_array([](auto& v) { v.clear(); });
}

void InteractionStore::reserve(std::size_t n) {
  for_each_array([n](auto& v) { v.reserve(n); });
}

void InteractionStore::push(Index a, Index b, InteractionKind k, const LinkHistory& h) {
  assert(a < b);
  first.push_back(a);
  second.push_back(b);
  history.push_back(h);
  history.back().kind = k;
  shear_force.push_back(Vec3::Zero());
  moment.push_back(Vec3::Zero());
  normal_force.push_back(0.0);
}

void InteractionStore::build_adjacency(std::size_t n_particles, std::size_t block) {
  assert(block > 0);
  // Interaction k is in second_list when its first DE lies in an earlier block
  // than its second.
  auto crosses = [&](std::size_t k) { return first[k] < second[k] / block * block; };
  first_offset.assign(n_particles + 1, 0);
  second_offset.assign(n_particles + 1, 0);
  for (std::size_t k = 0; k < size(); ++k) {
    assert(k == 0 || first[k - 1] <= first[k]);  // sorted by first
    ++first_offset[first[k] + 1];
    if (crosses(k)) ++second_offset[second[k] + 1];
  }
  for (std::size_t p = 0; p < n_particles; ++p) {
    first_offset[p + 1] += first_offset[p];
    second_offset[p + 1] += second_offset[p];
  }
  second_list.resize(second_offset[n_particles]);
  second_list.shrink_to_fit();
  second_list_first.resize(second_list.size());
  second_list_first.shrink_to_fit();
  std::vector<Index> fill(second_offset.begin(), second_offset.end() - 1);
  // Interactions visited in increasing index: each DE's entries come out sorted.
  for (std::size_t k = 0; k < size(); ++k)
    if (crosses(k)) {
      const Index e = fill[second[k]]++;
      second_list[e] = static_cast<Index>(k);
      second_list_first[e] = first[k];
    }
}

}  // namespace demcrete
