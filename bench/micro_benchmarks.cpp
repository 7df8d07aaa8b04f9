// Google Benchmark micro-benchmarks: the time step of the bonded
// block (whose force loop is the link-force kernel, SPEC 3), and the neighbour
// search (cell grid, SPEC 3.4). Figures, never pass/fail: bench/README.md.
//   build/bench/demcrete_micro [--benchmark_filter=...]      (OMP_NUM_THREADS sets the threads)
#include <benchmark/benchmark.h>
#include <omp.h>

#include "block.hpp"
#include "contact/neighbour_search.hpp"

namespace demcrete {
namespace {

// One step of the bonded block; counters: the force phase (link forces + the
// gather per DE) per interaction, and DE-steps/s over the whole step.
void BM_BondedBlockStep(benchmark::State& state) {
  Simulation sim = bench::bonded_block(static_cast<std::size_t>(state.range(0)));
  for (int s = 0; s < 5; ++s) sim.step();  // warm caches
  const double forces_before = sim.timers.seconds[static_cast<int>(Phase::Forces)];
  const double start = omp_get_wtime();
  for (auto _ : state) sim.step();
  const double wall = omp_get_wtime() - start;
  const double forces = sim.timers.seconds[static_cast<int>(Phase::Forces)] - forces_before;
  const double steps = static_cast<double>(state.iterations());
  const double n_interactions = static_cast<double>(sim.interactions.size());
  state.counters["DEs"] = static_cast<double>(sim.particles.size());
  state.counters["interactions"] = n_interactions;
  state.counters["forces_ns_per_interaction"] = 1e9 * forces / (steps * n_interactions);
  state.counters["DE_steps_per_s"] = static_cast<double>(sim.particles.size()) * steps / wall;
  state.counters["threads"] = omp_get_max_threads();
  // Memory of the engine's arrays: per DE (its own data plus its links) and per interaction.
  const bench::Footprint f = bench::footprint(sim);
  state.counters["bytes_per_DE"] = (f.particle_bytes + f.interaction_bytes) / static_cast<double>(sim.particles.size());
  state.counters["bytes_per_interaction"] = f.interaction_bytes / n_interactions;
}
BENCHMARK(BM_BondedBlockStep)->Arg(20000)->Arg(80000)->Arg(320000)->Unit(benchmark::kMillisecond)->UseRealTime();

// Candidate pairs within R_i + R_j + skin on the same block (what a Verlet
// rebuild does before merging with the store).
void BM_NeighbourSearch(benchmark::State& state) {
  Simulation sim = bench::bonded_block(static_cast<std::size_t>(state.range(0)), false);
  std::vector<CandidatePair> pairs;
  for (auto _ : state) {
    find_pairs(sim.particles.position, sim.particles.radius, 1.0, 0.0005, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["DEs"] = static_cast<double>(sim.particles.size());
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.counters["DEs_per_s"] = benchmark::Counter(static_cast<double>(sim.particles.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = omp_get_max_threads();
}
BENCHMARK(BM_NeighbourSearch)->Arg(20000)->Arg(80000)->Unit(benchmark::kMillisecond)->UseRealTime();

// The cohesive-link search at t = 0 (lambda = 1.5: about 8.5 links per DE).
void BM_LinkSearch(benchmark::State& state) {
  Simulation sim = bench::bonded_block(static_cast<std::size_t>(state.range(0)), false);
  std::vector<CandidatePair> pairs;
  for (auto _ : state) {
    find_pairs(sim.particles.position, sim.particles.radius, 1.5, 0.0, pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.counters["DEs_per_s"] = benchmark::Counter(static_cast<double>(sim.particles.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LinkSearch)->Arg(20000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace demcrete

BENCHMARK_MAIN();
