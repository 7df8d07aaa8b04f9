// Link-state statistics (SPEC 3.1, 6): counts and fractions per state over the
// initial concrete cohesive links, and the damage of each DE.
#pragma once
#include <array>
#include <vector>

#include "laws/link_state.hpp"

namespace demcrete {

class Simulation;

struct LinkStatistics {
  std::size_t initial_cohesive = 0;  // concrete cohesive links created at t = 0
  std::array<std::size_t, 7> by_state{};  // indexed by LinkState
  std::size_t ever_hardened = 0;
  std::size_t in_tension = 0;        // F > 0
  std::size_t broken = 0;
  double fraction(std::size_t count) const {
    return initial_cohesive ? static_cast<double>(count) / static_cast<double>(initial_cohesive) : 0.0;
  }
  LinkStatistics& operator+=(const LinkStatistics& o) {
    initial_cohesive += o.initial_cohesive;
    for (std::size_t i = 0; i < by_state.size(); ++i) by_state[i] += o.by_state[i];
    ever_hardened += o.ever_hardened;
    in_tension += o.in_tension;
    broken += o.broken;
    return *this;
  }
  std::size_t hardening() const {
    return by_state[static_cast<int>(LinkState::Hardening1)] + by_state[static_cast<int>(LinkState::Hardening2)];
  }
};

LinkStatistics link_statistics(const Simulation& sim);

// Per DE: broken cohesive links / initial cohesive links (0 for a DE without any).
std::vector<double> damage_per_de(const Simulation& sim);

}  // namespace demcrete
