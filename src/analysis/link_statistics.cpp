#include "analysis/link_statistics.hpp"

#include "core/comm.hpp"
#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace demcrete {

LinkStatistics link_statistics(const Simulation& sim) {
  // Taken at every series sample: counted per block in parallel, then added
  // (integer counts, so the order does not matter). On several MPI ranks each
  // counts the interactions of its share (those it holds up to date) and the
  // counts are summed over the ranks.
  const InteractionStore& s = sim.interactions;
  const ParticleStore& P = sim.particles;
  const auto [own_begin, own_end] = sim.own_interactions();
  std::vector<LinkStatistics> partial(block_count(own_end - own_begin));
  for_blocks(own_end - own_begin, [&](std::size_t begin, std::size_t end, std::size_t block) {
    LinkStatistics st;
    for (std::size_t k = own_begin + begin; k < own_begin + end; ++k) {
      const LinkHistory& h = s.history[k];
      const Index i = s.first[k], j = s.second[k];
      const double force = s.normal_force[k];
      if (h.flags & kWasCohesive) {
        ++st.initial_cohesive;
        ++st.by_state[static_cast<int>(reported_state(h))];
        if (h.flags & kEverHardened) ++st.ever_hardened;
        if (is_broken_link(h)) {
          ++st.broken;
          if (h.flags & kBrokeInShear) ++st.broken_in_shear;
        } else if (force > 0.0) {
          ++st.in_tension;
        }
      }
      // The paper's counts: the concrete's interactions that carry force now.
      const bool concrete = P.material[i] == Material::Concrete || P.material[j] == Material::Concrete;
      if (!concrete || (P.fixed[i] != 0 && P.fixed[j] != 0)) continue;
      const bool intact_link = h.kind == InteractionKind::ConcreteLink;
      if (!intact_link && !(h.kind == InteractionKind::Contact && force < 0.0)) continue;
      ++st.carrying;
      if (intact_link ? (h.flags & kEverHardened) != 0 : h.max_closure > 0.0) ++st.carrying_hardened;
      if (force > 0.0) ++st.carrying_in_tension;
    }
    partial[block] = st;
  });
  LinkStatistics total;
  for (const LinkStatistics& st : partial) total += st;
  if (comm::ranks() > 1) {
    std::vector<std::size_t*> fields = {&total.carrying,      &total.carrying_hardened, &total.carrying_in_tension,
                                        &total.initial_cohesive, &total.ever_hardened, &total.in_tension,
                                        &total.broken,        &total.broken_in_shear};
    for (std::size_t& n : total.by_state) fields.push_back(&n);
    std::vector<unsigned long long> counts;
    for (const std::size_t* f : fields) counts.push_back(*f);
    comm::sum_over_ranks(counts);
    for (std::size_t c = 0; c < fields.size(); ++c) *fields[c] = counts[c];
  }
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
    if (is_broken_link(h)) {
      broken[s.first[k]] += 1.0;
      broken[s.second[k]] += 1.0;
    }
  }
  for (std::size_t p = 0; p < n; ++p) broken[p] = initial[p] > 0.0 ? broken[p] / initial[p] : 0.0;
  return broken;
}

}  // namespace demcrete
