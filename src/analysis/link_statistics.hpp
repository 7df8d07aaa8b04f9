// Interaction statistics (SPEC 3.1, 6): the paper's two counts, the states of
// the initial concrete links, and the damage of each DE. The definitions are
// in docs/model.md ("The paper's counts").
#pragma once
#include <array>
#include <vector>

#include "laws/link_state.hpp"

namespace demcrete {

class Simulation;

struct LinkStatistics {
  // The paper's counts, over the interactions of the concrete that can carry
  // force now: intact concrete links (concrete-concrete and concrete-steel) and
  // contacts touching a concrete DE, leaving out those between two fixed DEs.
  std::size_t carrying = 0;
  std::size_t carrying_hardened = 0;    // "reached the hardening stage": a link past delta1 at some time
                                        // (on BC/CD or unloading from it), a contact compacted
  std::size_t carrying_in_tension = 0;  // "under tension loading": normal force > 0
  // Over the concrete cohesive links created at t = 0, whatever they are now.
  std::size_t initial_cohesive = 0;
  std::array<std::size_t, 7> by_state{};  // indexed by LinkState, broken links as Broken
  std::size_t ever_hardened = 0;     // kEverHardened while a link
  std::size_t in_tension = 0;        // intact, F > 0
  std::size_t broken = 0;
  std::size_t broken_in_shear = 0;   // lost their cohesion by sliding
  double fraction(std::size_t count) const {
    return initial_cohesive ? static_cast<double>(count) / static_cast<double>(initial_cohesive) : 0.0;
  }
  double carrying_fraction(std::size_t count) const {
    return carrying ? static_cast<double>(count) / static_cast<double>(carrying) : 0.0;
  }
  double hardening_fraction() const { return carrying_fraction(carrying_hardened); }
  double tension_fraction() const { return carrying_fraction(carrying_in_tension); }
  LinkStatistics& operator+=(const LinkStatistics& o) {
    carrying += o.carrying;
    carrying_hardened += o.carrying_hardened;
    carrying_in_tension += o.carrying_in_tension;
    initial_cohesive += o.initial_cohesive;
    for (std::size_t i = 0; i < by_state.size(); ++i) by_state[i] += o.by_state[i];
    ever_hardened += o.ever_hardened;
    in_tension += o.in_tension;
    broken += o.broken;
    broken_in_shear += o.broken_in_shear;
    return *this;
  }
  // Initial links on BC or CD at this instant.
  std::size_t hardening_now() const {
    return by_state[static_cast<int>(LinkState::Hardening1)] + by_state[static_cast<int>(LinkState::Hardening2)];
  }
};

// The counts over the whole store. On several MPI ranks each rank counts its
// share and the counts are summed: every rank must call it at the same point.
LinkStatistics link_statistics(const Simulation& sim);

// Per DE: broken cohesive links / initial cohesive links (0 for a DE without any).
std::vector<double> damage_per_de(const Simulation& sim);

}  // namespace demcrete
