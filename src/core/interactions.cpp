#include "core/interactions.hpp"

#include <cassert>

namespace demcrete {

void InteractionStore::clear() {
  first.clear();
  second.clear();
  kind.clear();
  history.clear();
  shear_force.clear();
  moment.clear();
  normal_force.clear();
}

void InteractionStore::push(Index a, Index b, InteractionKind k, const LinkHistory& h) {
  assert(a < b);
  first.push_back(a);
  second.push_back(b);
  kind.push_back(k);
  history.push_back(h);
  shear_force.push_back(Vec3::Zero());
  moment.push_back(Vec3::Zero());
  normal_force.push_back(0.0);
}

void InteractionStore::resize_results() {
  const std::size_t n = size();
  force_on_second.assign(n, Vec3::Zero());
  torque_on_first.assign(n, Vec3::Zero());
  torque_on_second.assign(n, Vec3::Zero());
}

void InteractionStore::build_adjacency(std::size_t n_particles) {
  adjacency_offset.assign(n_particles + 1, 0);
  for (std::size_t k = 0; k < size(); ++k) {
    ++adjacency_offset[first[k] + 1];
    ++adjacency_offset[second[k] + 1];
  }
  for (std::size_t p = 0; p < n_particles; ++p) adjacency_offset[p + 1] += adjacency_offset[p];
  adjacency.resize(adjacency_offset[n_particles]);
  std::vector<Index> fill(adjacency_offset.begin(), adjacency_offset.end() - 1);
  // Interactions visited in increasing index: each DE's entries come out sorted.
  for (std::size_t k = 0; k < size(); ++k) {
    adjacency[fill[first[k]]++] = static_cast<Index>(2 * k);
    adjacency[fill[second[k]]++] = static_cast<Index>(2 * k + 1);
  }
}

}  // namespace demcrete
