// Flat store of every DE-DE interaction: cohesive links (with their history),
// rebar links and frictional contacts (SPEC 3). Sorted by (first, second) with
// first < second, so merging a new neighbour list keeps histories and the order
// of every sum is fixed.
#pragma once
#include <vector>

#include "core/vec.hpp"
#include "laws/link_state.hpp"

namespace demcrete {

struct InteractionStore {
  // Persistent state (written to checkpoints).
  std::vector<Index> first, second;       // DE indices, first < second
  std::vector<InteractionKind> kind;
  std::vector<LinkHistory> history;       // normal-law history and state
  std::vector<Vec3> shear_force;          // N, on `second`, in the current tangent plane
  std::vector<Vec3> moment;               // N m, on `second` (links only)
  std::vector<double> normal_force;       // N, SPEC sign (> 0 tension), at the last step

  // Results of the last force evaluation (recomputed every step).
  std::vector<Vec3> force_on_second;      // N; `first` receives the opposite
  std::vector<Vec3> torque_on_first;      // N m
  std::vector<Vec3> torque_on_second;     // N m

  // Per-DE adjacency (CSR), rebuilt with the list: the interactions of DE p are
  // adjacency[adjacency_offset[p] .. adjacency_offset[p+1]), in increasing order.
  std::vector<Index> adjacency_offset;
  std::vector<Index> adjacency;           // interaction index * 2 + (1 if p is `second`)

  std::size_t size() const { return first.size(); }
  void clear();
  // Appends an interaction with zero history (keep the list sorted: see merge).
  void push(Index a, Index b, InteractionKind k, const LinkHistory& h = {});
  void resize_results();
  void build_adjacency(std::size_t n_particles);
};

}  // namespace demcrete
