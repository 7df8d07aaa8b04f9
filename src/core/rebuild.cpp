// The neighbour list of the step (SPEC 2): rebuilt when the Verlet skin is used
// up, by merging the candidate pairs into the sorted interaction store in place;
// otherwise the wall and body contact lists alone when a wall or body moved
// (core/body_contacts.cpp).
#include "core/simulation.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact/neighbour_search.hpp"

namespace demcrete {

void Simulation::update_neighbours() {
  if (needs_rebuild()) {
    rebuild_neighbours();
  } else if (needs_body_rebuild()) {
    ScopedPhase timer(timers, Phase::Neighbour);
    ++body_rebuild_count;
    rebuild_body_contacts();
    mark_body_build();
  }
}

void Simulation::move_particle(Index p, const Vec3& x) {
  if (p >= particles.size()) throw std::out_of_range("move_particle: no DE " + std::to_string(p));
  particles.position[p] = x;
  rebuild_requested_ = true;  // the displacement bound of the list and the skips no longer holds
}

bool Simulation::needs_rebuild() const {
  // Two DEs approach each other by at most twice the largest displacement.
  return rebuild_requested_ || 2.0 * max_displacement_ > skin_;
}

void Simulation::rebuild_neighbours() {
  ScopedPhase timer(timers, Phase::Neighbour);
  // On several ranks: each rank's own interactions alone, which it merges with
  // the pairs it finds among the DEs near its own (core/ghost_layer.cpp;
  // assign_ranks then shares them out anew).
  const bool by_share = ranks_current();
  if (by_share) {
    keep_own_interactions();
  } else if (store_is_local_) {  // (the DEs added or removed between two steps on several ranks)
    throw std::logic_error("rebuild_neighbours: the DEs changed while the ranks held their own interactions");
  }
  ++rebuild_count;
  // DEs moved from outside the step: no interaction is known to be at rest.
  const bool moved_from_outside = rebuild_requested_;
  rebuild_requested_ = false;
  find_candidate_pairs();  // core/ghost_layer.cpp: each rank searches its share

  // Merge the sorted candidate pairs with the sorted store: links (intact or
  // broken) and compacted contacts are kept for good; contacts are kept, with their shear history,
  // while their pair is still a candidate; new candidates start as contacts.
  // In place, so that the store is never held twice (the peak memory of a run):
  // (1) one forward walk compacts the kept interactions to the front of the
  // store and the new candidates to the front of the candidate buffer (both stay
  // sorted, their keys are disjoint); (2) each array grows to its exact final
  // size, one at a time, and a backward merge interleaves the two.
  InteractionStore& s = interactions;
  auto key_store = [&](std::size_t k) { return (std::uint64_t(s.first[k]) << 32) | s.second[k]; };
  auto key_pair = [&](std::size_t c) {
    return (std::uint64_t(pair_buffer_[c].first) << 32) | pair_buffer_[c].second;
  };
  // A contact that has compacted keeps its history too (its plastic closure),
  // so that the forces never depend on when the list is rebuilt.
  auto outlives = [&](std::size_t k) {
    const LinkHistory& h = s.history[k];
    return h.kind != InteractionKind::Contact || (h.flags & (kWasCohesive | kWasSteel)) || h.max_closure > 0.0;
  };
  std::size_t kept = 0, added = 0;
  auto keep = [&](std::size_t k) {  // kept <= k: a forward copy is safe
    s.first[kept] = s.first[k];
    s.second[kept] = s.second[k];
    s.history[kept] = s.history[k];
    if (moved_from_outside) s.history[kept].flags &= static_cast<std::uint8_t>(~kFrozenAtRest);
    s.shear_force[kept] = s.shear_force[k];
    s.moment[kept] = s.moment[k];
    s.normal_force[kept] = s.normal_force[k];
    ++kept;
  };
  {
    std::size_t a = 0, c = 0;
    const std::size_t n_old = s.size(), n_pairs = pair_buffer_.size();
    while (a < n_old || c < n_pairs) {
      if (c == n_pairs || (a < n_old && key_store(a) < key_pair(c))) {
        if (outlives(a)) keep(a);
        ++a;
      } else if (a == n_old || key_pair(c) < key_store(a)) {
        pair_buffer_[added++] = pair_buffer_[c];  // added <= c
        ++c;
      } else {
        keep(a);  // a contact whose pair is still a candidate, or a link
        ++a;
        ++c;
      }
    }
  }
  const std::size_t total = kept + added;
  // Backward merge of store[0, kept) and the new pairs [0, added) into [0, total),
  // one array at a time: `from_store` says, for each output slot from the end,
  // whether it takes the next store entry (true) or the next new pair.
  std::vector<bool> from_store(total);
  {
    std::size_t a = kept, c = added;
    for (std::size_t out = total; out-- > 0;) {
      from_store[out] = c == 0 || (a > 0 && key_store(a - 1) > key_pair(c - 1));
      if (from_store[out]) --a; else --c;
    }
  }
  auto merge_array = [&](auto& v, auto&& value_of_pair) {
    v.reserve(total);  // exact: no growth slack
    v.resize(std::max(v.size(), total));
    std::size_t a = kept, c = added;
    for (std::size_t out = total; out-- > 0;) {
      if (from_store[out]) v[out] = v[--a];
      else v[out] = value_of_pair(--c);
    }
    v.resize(total);
  };
  merge_array(s.first, [&](std::size_t c) { return pair_buffer_[c].first; });
  merge_array(s.second, [&](std::size_t c) { return pair_buffer_[c].second; });
  merge_array(s.history, [](std::size_t) { return LinkHistory{}; });
  merge_array(s.shear_force, [](std::size_t) { return Vec3(Vec3::Zero()); });
  merge_array(s.moment, [](std::size_t) { return Vec3(Vec3::Zero()); });
  merge_array(s.normal_force, [](std::size_t) { return 0.0; });
  // The displacements restart from 0: no contact asleep. (On several ranks
  // assign_ranks sets the layout, once the ghosts are in: set_layout.)
  if (!by_share) {
    interactions.build_adjacency(particles.size(), force_block_size(particles.size()));
    apart_wake_.assign(total, 0);
  }

  rebuild_body_contacts();
  // The candidate buffer is not kept between builds (8 bytes per pair: it
  // would add about 70 bytes per DE to the resident memory for nothing).
  std::vector<CandidatePair>().swap(pair_buffer_);
  mark_body_build();
  max_displacement_ = 0.0;
}

}  // namespace demcrete
