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
  std::vector<LinkHistory> history;       // kind, normal-law history and state
  std::vector<Vec3> shear_force;          // N, on `second`, in the current tangent plane
  std::vector<Vec3> moment;               // N m, on `second` (links only)
  std::vector<double> normal_force;       // N, SPEC sign (> 0 tension), at the last step

  // No per-step results are stored per interaction (docs/performance.md): the
  // force loop adds each interaction's force and torques to its `first` DE
  // directly, and the `second` DE takes them back from the persistent state
  // (normal_force, shear_force, moment) and the positions in a second pass.

  // Per-DE index (CSR), rebuilt with the list. The store is sorted by first, so
  // the interactions with first == p are [first_offset[p], first_offset[p+1]).
  // second_list[second_offset[p] .. second_offset[p+1]) holds, in increasing
  // order, those with second == p whose first lies in an earlier block of
  // `block` DEs (the force loop's blocks): the ones the gather adds to p (the
  // force loop gives p its terms from its own block).
  std::vector<Index> first_offset;
  std::vector<Index> second_offset;
  std::vector<Index> second_list;
  // first[second_list[e]] beside each entry: the gather loads that DE's position
  // without waiting for the load of first[k] (a chain of dependent loads less).
  std::vector<Index> second_list_first;

  // fn(array) for each persistent array (first, second, history, shear_force,
  // moment, normal_force): what a change of layout does to every one alike.
  template <class Fn>
  void for_each_array(Fn&& fn) {
    fn(first);
    fn(second);
    fn(history);
    fn(shear_force);
    fn(moment);
    fn(normal_force);
  }

  std::size_t size() const { return first.size(); }
  void clear();
  void reserve(std::size_t n);
  // Appends an interaction of kind k with history h (h.kind is set to k; keep the
  // list sorted: see merge).
  void push(Index a, Index b, InteractionKind k, const LinkHistory& h = {});
  void build_adjacency(std::size_t n_particles, std::size_t block);
  // Bytes held per interaction by the persistent arrays (for the benchmarks).
  static constexpr std::size_t persistent_bytes_per_interaction() {
    return 2 * sizeof(Index) + sizeof(LinkHistory) + 2 * sizeof(Vec3) + sizeof(double);
  }
};

}  // namespace demcrete
