#include "analysis/link_statistics.hpp"

#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace demcrete {

LinkStatistics link_statistics(const Simulation& sim) {
  // Taken at every series sample: counted per block in parallel, then added
  // (integer counts, so the order does not matter).
  const InteractionStore& s = sim.interactions;
  std::vector<LinkStatistics> partial(block_count(s.size()));
  for_blocks(s.size(), [&](std::size_t begin, std::size_t end, std::size_t block) {
    LinkStatistics st;
    for (std::size_t k = begin; k < end; ++k) {
      const LinkHistory& h = s.history[k];
      if (!(h.flags & kWasCohesive)) continue;
      ++st.initial_cohesive;
      ++st.by_state[static_cast<int>(h.state)];
      if (h.flags & kEverHardened) ++st.ever_hardened;
      if (h.state == LinkState::Broken) ++st.broken;
      else if (s.normal_force[k] > 0.0) ++st.in_tension;
    }
    partial[block] = st;
  });
  LinkStatistics total;
  for (const LinkStatistics& st : partial) total += st;
  return total;
}

std::vector<double> damage_per_de(const Simulation& sim) {
  const InteractionStore& s = sim.interactions;
  const std::size_t n = sim.particles.size();
  std::vector<double> broken(n, 0.0), initial(n, 0.0);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const LinkHistory& h = s.history[k];
    if (!(h.flags & kWasCohesive)) continue;
    initial[s.first[k]] += 1.0;
    initial[s.second[k]] += 1.0;
    if (h.state == LinkState::Broken) {
      broken[s.first[k]] += 1.0;
      broken[s.second[k]] += 1.0;
    }
  }
  for (std::size_t p = 0; p < n; ++p) broken[p] = initial[p] > 0.0 ? broken[p] / initial[p] : 0.0;
  return broken;
}

}  // namespace demcrete
