#include "scenario/run_loop.hpp"

#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "analysis/link_statistics.hpp"
#include "core/comm.hpp"
#include "io/atomic_file.hpp"
#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/vtk.hpp"
#include "scenario/run_session.hpp"

namespace demcrete {

std::vector<SeriesColumn> standard_series_columns() {
  return {
      {"t_s", [](const Simulation& s) { return s.time; }},
      {"step", [](const Simulation& s) { return static_cast<double>(s.step_count); }},
      {"kinetic_energy_j", [](const Simulation& s) { return s.kinetic_energy(); }},
      {"elastic_energy_j", [](const Simulation& s) { return s.elastic_energy(); }},
      {"damping_dissipation_j", [](const Simulation& s) { return s.energy.damping; }},
      {"friction_dissipation_j", [](const Simulation& s) { return s.energy.friction; }},
      {"plastic_dissipation_j", [](const Simulation& s) { return s.energy.plastic; }},
      {"rupture_dissipation_j", [](const Simulation& s) { return s.energy.rupture; }},
      {"boundary_work_j", [](const Simulation& s) { return s.energy.boundary_work; }},
      {"gravity_work_j", [](const Simulation& s) { return s.energy.gravity_work; }},
      {"energy_balance_error", [](const Simulation& s) { return s.energy_snapshot().balance_error(); }},
  };
}

std::vector<SeriesColumn> link_series_columns(LinkSampleHook on_sample) {
  // The paper's counts and the states of the initial concrete links (SPEC 3.1,
  // 6); the statistics are computed once per sample and shared by the columns.
  struct Cache {
    const Simulation* sim = nullptr;
    std::int64_t step = -1;
    LinkStatistics stats;
  };
  auto cache = std::make_shared<Cache>();
  auto stats = [cache, on_sample](const Simulation& s) -> const LinkStatistics& {
    if (cache->sim != &s || cache->step != s.step_count) {
      cache->sim = &s;
      cache->step = s.step_count;
      cache->stats = link_statistics(s);
      if (on_sample) on_sample(s, cache->stats);
    }
    return cache->stats;
  };
  auto column = [stats](std::string header, auto value) {
    return SeriesColumn{std::move(header), [stats, value](const Simulation& s) { return value(stats(s)); }};
  };
  auto of_initial = [](auto count) { return [count](const LinkStatistics& st) { return st.fraction(count(st)); }; };
  auto state = [of_initial](LinkState ls) {
    return of_initial([ls](const LinkStatistics& st) { return st.by_state[static_cast<int>(ls)]; });
  };
  return {
      // The paper's counts (docs/model.md), over the interactions carrying force now.
      column("hardening_fraction", [](const LinkStatistics& st) { return st.hardening_fraction(); }),
      column("tension_fraction", [](const LinkStatistics& st) { return st.tension_fraction(); }),
      column("carrying_interactions", [](const LinkStatistics& st) { return static_cast<double>(st.carrying); }),
      // Other readings, over the concrete links created at t = 0.
      column("hardening_now_link_fraction", of_initial([](const LinkStatistics& st) { return st.hardening_now(); })),
      column("hardening_ever_fraction", of_initial([](const LinkStatistics& st) { return st.ever_hardened; })),
      column("tension_link_fraction", of_initial([](const LinkStatistics& st) { return st.in_tension; })),
      column("broken_fraction", of_initial([](const LinkStatistics& st) { return st.broken; })),
      column("broken_in_shear_fraction", of_initial([](const LinkStatistics& st) { return st.broken_in_shear; })),
      column("elastic_fraction", state(LinkState::Elastic)),
      column("hardening1_fraction", state(LinkState::Hardening1)),
      column("hardening2_fraction", state(LinkState::Hardening2)),
      column("unloading_fraction", state(LinkState::Unloading)),
      column("softening_fraction", state(LinkState::Softening)),
  };
}

LoopControl loop_control(const SimulationParams& p, double dt, std::int64_t steps, std::int64_t rows,
                         std::int64_t snapshots) {
  LoopControl c;
  c.steps = steps;
  if (p.steps > 0 || p.duration_s > 0.0) c.steps = steps_for(p, dt);
  c.series_every = p.series_every > 0 ? p.series_every : std::max<std::int64_t>(1, c.steps / rows);
  c.vtk_every = p.vtk_every > 0 ? p.vtk_every : p.vtk_every < 0 ? 0 : std::max<std::int64_t>(1, c.steps / snapshots);
  return c;
}

void add_standard_outputs(LoopControl& control, bool with_links, LinkSampleHook on_sample) {
  bool has_time = false;
  for (const SeriesColumn& c : control.columns) has_time = has_time || c.header == "t_s";
  for (SeriesColumn& c : standard_series_columns())
    if (!(has_time && c.header == "t_s")) control.columns.push_back(std::move(c));
  if (!with_links) return;
  for (SeriesColumn& c : link_series_columns(std::move(on_sample))) control.columns.push_back(std::move(c));
  control.particle_fields = [](const Simulation& s) { return std::vector<VtkField>{{"damage", 1, damage_per_de(s), VtkType::Float32}}; };
}

std::int64_t steps_for(const SimulationParams& p, double dt) {
  if (p.steps > 0) return p.steps;
  // In double first: duration_s / dt may exceed any integer, or round to 0 steps.
  const double steps = std::ceil(p.duration_s / dt - 1e-9);
  if (!(steps >= 1.0 && steps <= static_cast<double>(bounds::kMaxSteps)))
    throw InputError("simulation.duration_s", -1,
                     fmt::format("{:g} s at the time step dt = {:g} s is {:g} steps; expected a duration of 1 to "
                                 "{} steps (or simulation.steps)",
                                 p.duration_s, dt, steps + 0.0, bounds::kMaxSteps));
  return static_cast<std::int64_t>(steps);
}

LoopResult run_loop(Simulation& sim, const LoopControl& control, const RunSettings& settings) {
  RunSession session(sim, control, settings);
  session.advance(control.steps);
  return session.result();
}

nlohmann::json standard_summary(const Simulation& sim, const LoopResult& loop, const std::string& scenario_name,
                                const std::string& type) {
  nlohmann::json j;
  const std::size_t n = sim.particles.size();
  j["scenario"] = scenario_name;
  j["type"] = type;
  j["n_particles"] = n;
  j["n_links_initial"] = sim.initial_link_count();
  j["mean_links_per_de"] = n ? 2.0 * static_cast<double>(sim.initial_link_count()) / static_cast<double>(n) : 0.0;
  j["dt_s"] = sim.dt;
  j["dt_critical_s"] = sim.dt_critical;
  j["dt_safety"] = sim.params.simulation.dt_safety;
  j["steps"] = loop.steps;
  j["simulated_time_s"] = sim.time;
  j["threads"] = omp_get_max_threads();  // per rank
  j["ranks"] = comm::ranks();
  if (comm::ranks() > 1) {
    j["border_interactions"] = sim.border_interaction_count();
    j["border_des"] = sim.border_de_count();
    j["border_messages"] = sim.border_message_count();
    // A build's exchange, the mean over this session's builds by share: the DE
    // records sent (the ghost layer, then the new shares' missing DEs) and the
    // cells listed (each received by every rank), over all ranks.
    const double builds = static_cast<double>(std::max<std::int64_t>(1, sim.builds_by_share()));
    j["build_de_records"] = static_cast<double>(sim.build_de_record_count()) / builds;
    j["build_cells"] = static_cast<double>(sim.build_cell_count()) / builds;
  }
  j["wall_s"] = loop.wall_s;
  j["particle_steps_per_s"] =
      loop.wall_s > 0 ? static_cast<double>(n) * static_cast<double>(loop.session_steps) / loop.wall_s : 0.0;
  j["neighbour_rebuilds"] = sim.rebuild_count;
  j["body_contact_rebuilds"] = sim.body_rebuild_count;
  const EnergySnapshot e = sim.energy_snapshot();
  j["energy_balance_error"] = e.balance_error();
  j["energy_balance_error_max_abs"] = loop.max_abs_balance_error;
  j["energy_j"] = {{"kinetic", e.kinetic},
                   {"elastic", e.elastic},
                   {"initial_total", e.initial_total},
                   {"damping_dissipation", e.ledger.damping},
                   {"friction_dissipation", e.ledger.friction},
                   {"plastic_dissipation", e.ledger.plastic},
                   {"rupture_dissipation", e.ledger.rupture},
                   {"boundary_work", e.ledger.boundary_work},
                   {"gravity_work", e.ledger.gravity_work}};
  if (!loop.stop_reason.empty()) j["stop_reason"] = loop.stop_reason;
  // false: stopped by a signal before its end (`demcrete run --restart` continues it).
  j["completed"] = loop.interrupted_by == 0;
  if (loop.interrupted_by != 0 && !loop.checkpoint.empty()) j["checkpoint"] = loop.checkpoint;
  return j;
}

std::string performance_report(const Simulation& sim, const LoopResult& loop) {
  const double n = static_cast<double>(sim.particles.size());
  std::string r;
  r += fmt::format("Performance: {:.4g} steps/s, {:.4g} DE-steps/s, {} DEs, {} steps in {:.3f} s on {} threads\n",
                   loop.wall_s > 0 ? loop.session_steps / loop.wall_s : 0.0,
                   loop.wall_s > 0 ? n * loop.session_steps / loop.wall_s : 0.0, sim.particles.size(), loop.session_steps,
                   loop.wall_s, omp_get_max_threads());
  r += fmt::format("{:<10} | {:>10} | {:>6}\n", "Phase", "time (s)", "%");
  r += "-----------+------------+-------\n";
  double other = loop.wall_s;
  for (int p = 0; p < static_cast<int>(Phase::Count); ++p) {
    if (static_cast<Phase>(p) == Phase::Other) continue;
    other -= sim.timers.seconds[p];
  }
  for (int p = 0; p < static_cast<int>(Phase::Count); ++p) {
    const Phase phase = static_cast<Phase>(p);
    const double s = phase == Phase::Other ? std::max(0.0, other) : sim.timers.seconds[p];
    r += fmt::format("{:<10} | {:>10.4f} | {:>6.2f}\n", PhaseTimers::name(phase), s, loop.wall_s > 0 ? 100.0 * s / loop.wall_s : 0.0);
  }
  return r;
}

}  // namespace demcrete
