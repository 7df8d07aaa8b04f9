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
#include "io/atomic_file.hpp"
#include "core/error.hpp"
#include "io/input_bounds.hpp"
#include "io/vtk.hpp"
#include "scenario/interrupt.hpp"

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
  control.particle_fields = [](const Simulation& s) { return std::vector<VtkField>{{"damage", 1, damage_per_de(s)}}; };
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

namespace {

// The first non-finite value of the state (DEs, then walls, then bodies), in
// words, or "" when every value is finite. Read at samples only: it changes no
// bit of a run, and costs one pass over the DEs per series row.
std::string non_finite_state(const Simulation& sim) {
  const auto finite = [](const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); };
  const auto shown = [](const Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z()); };
  const ParticleStore& P = sim.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (!finite(P.position[i])) return fmt::format("DE {} position {} m", i, shown(P.position[i]));
    if (!finite(P.velocity[i])) return fmt::format("DE {} velocity {} m/s", i, shown(P.velocity[i]));
    if (!finite(P.angular_velocity[i]))
      return fmt::format("DE {} angular velocity {} rad/s", i, shown(P.angular_velocity[i]));
  }
  for (std::size_t w = 0; w < sim.walls.size(); ++w)
    if (!finite(sim.walls[w].point) || !finite(sim.walls[w].force))
      return fmt::format("wall {} force {} N", w, shown(sim.walls[w].force));
  for (std::size_t b = 0; b < sim.bodies.size(); ++b) {
    const RigidBody& body = sim.bodies[b];
    if (!finite(body.position) || !finite(body.velocity) || !finite(body.angular_velocity))
      return fmt::format("body {} velocity {} m/s", b, shown(body.velocity));
  }
  if (!std::isfinite(sim.kinetic_energy())) return "kinetic energy not finite";
  return "";
}

std::string format_duration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// The progress shown while a run goes: a line redrawn on a terminal, or off one
// (a pipe, a batch job) a record every 5 % of the steps or 30 s.
class Progress {
 public:
  Progress(const RunSettings& settings, std::int64_t steps, std::int64_t first_step)
      : settings_(settings), steps_(steps), first_step_(first_step), start_(omp_get_wtime()), last_(start_) {}
  // A run continued from a checkpoint starts its records at the next multiple of 5 %.
  void start_at(std::int64_t s) {
    while (s >= next_percent_step()) percent_ += 5;
  }

  void after_step(const Simulation& sim, std::int64_t s) {
    if (!settings_.progress && !settings_.progress_records) return;
    const double now = omp_get_wtime();
    const auto rate = [&] { return (sim.step_count - first_step_) / std::max(now - start_, 1e-9); };
    if (settings_.progress && now - last_ > 0.5) {
      last_ = now;
      std::fprintf(stderr, "\r  t = %.4e s  step %lld/%lld  %.3g DE-steps/s  ETA %s   ", sim.time,
                   static_cast<long long>(s), static_cast<long long>(steps_),
                   rate() * static_cast<double>(sim.particles.size()), format_duration((steps_ - s) / rate()).c_str());
      std::fflush(stderr);
    } else if (settings_.progress_records && (s >= next_percent_step() || now - last_ >= 30.0) && s < steps_) {
      last_ = now;
      start_at(s);
      std::fprintf(stderr, "progress: %.0f %%, step %lld/%lld, t = %.6g s, %s elapsed, ETA %s\n",
                   100.0 * static_cast<double>(s) / static_cast<double>(steps_), static_cast<long long>(s),
                   static_cast<long long>(steps_), sim.time, format_duration(now - start_).c_str(),
                   format_duration((steps_ - s) / rate()).c_str());
      std::fflush(stderr);
    }
  }
  void finish() const {
    if (settings_.progress) std::fprintf(stderr, "\r%100s\r", "");
  }

 private:
  std::int64_t next_percent_step() const { return (steps_ * (percent_ + 5) + 99) / 100; }

  const RunSettings& settings_;
  std::int64_t steps_, first_step_;
  double start_, last_;
  std::int64_t percent_ = 0;  // the last multiple of 5 % reported
};

// Opens series.csv: new with its header, or, continuing from a checkpoint, cut
// back to the rows the checkpoint had (a killed run may have written more).
std::ofstream open_series(const std::filesystem::path& file, const LoopControl& control, const RunRecord* restart) {
  namespace fs = std::filesystem;
  if (restart) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec || size < static_cast<std::uintmax_t>(restart->series_bytes))
      throw CheckpointError(file.string(), fmt::format("has fewer bytes than the checkpoint's {} rows ({} bytes); "
                                                       "it is not this run's series", restart->series_rows,
                                                       restart->series_bytes));
    fs::resize_file(file, static_cast<std::uintmax_t>(restart->series_bytes));
    std::ofstream series(file, std::ios::app);
    if (!series) throw std::runtime_error("cannot write " + file.string());
    return series;
  }
  std::ofstream series(file);
  if (!series) throw std::runtime_error("cannot write " + file.string());
  for (std::size_t c = 0; c < control.columns.size(); ++c) series << (c ? "," : "") << control.columns[c].header;
  series << "\n";
  return series;
}

}  // namespace

LoopResult run_loop(Simulation& sim, const LoopControl& control, const RunSettings& settings) {
  namespace fs = std::filesystem;
  LoopResult result;
  const fs::path out(settings.out_dir);
  const bool vtk = control.vtk_every > 0;
  RunRecord record;
  record.source = settings.source;
  const bool restart = !settings.restart_from.empty();
  if (restart) {
    read_checkpoint(settings.restart_from, sim, record);
    if (control.restore_state) control.restore_state(record.scenario_state);
    result.max_abs_balance_error = record.max_abs_balance_error;
    result.final_balance_error = record.final_balance_error;
    remove_stale_temporaries(out.string());
    if (vtk) remove_stale_temporaries((out / "vtk").string());
  } else {
    record.loop_first_step = sim.step_count;
  }
  std::ofstream series = open_series(out / "series.csv", control, restart ? &record : nullptr);
  if (vtk) fs::create_directories(out / "vtk");

  std::string diverged;  // set by a sample that finds a non-finite state
  const auto stop_if_diverged = [&]() {
    if (diverged.empty()) return;
    if (settings.progress) std::fprintf(stderr, "\r%100s\r", "");
    throw DivergedError(fmt::format("step {}, t = {:.6g} s: {}; the files written so far are kept in {}",
                                    sim.step_count, sim.time, diverged, settings.out_dir));
  };
  auto sample = [&]() {
    ScopedPhase timer(sim.timers, Phase::Output);
    char cell[32];
    for (std::size_t c = 0; c < control.columns.size(); ++c) {
      std::snprintf(cell, sizeof cell, "%.9g", control.columns[c].value(sim));
      series << (c ? "," : "") << cell;
    }
    series << "\n";
    series.flush();  // a long run's series can be followed while it runs
    ++record.series_rows;
    const double error = sim.energy_snapshot().balance_error();
    result.max_abs_balance_error = std::max(result.max_abs_balance_error, std::fabs(error));
    result.final_balance_error = error;
    diverged = non_finite_state(sim);
  };
  // Every file whole, then renamed: a run killed at any moment leaves each one valid.
  auto atomically = [](const fs::path& file, auto&& write) {
    write_file_atomically(file.string(), [&](const std::string& temporary) { write(temporary); });
  };
  auto snapshot = [&]() {
    ScopedPhase timer(sim.timers, Phase::Output);
    const std::string stem = fmt::format("{:08d}", sim.step_count);
    std::vector<VtkField> extra;
    if (control.particle_fields) extra = control.particle_fields(sim);
    const fs::path dir = out / "vtk";
    atomically(dir / ("particles_" + stem + ".vtu"), [&](const std::string& f) { write_particles_vtu(f, sim, extra); });
    atomically(dir / ("links_" + stem + ".vtu"), [&](const std::string& f) { write_links_vtu(f, sim); });
    record.particle_snapshots.push_back({sim.time, "particles_" + stem + ".vtu", 0});
    record.link_snapshots.push_back({sim.time, "links_" + stem + ".vtu", 0});
    atomically(dir / "particles.pvd", [&](const std::string& f) { write_pvd(f, record.particle_snapshots); });
    atomically(dir / "links.pvd", [&](const std::string& f) { write_pvd(f, record.link_snapshots); });
    // Rigid bodies (the missile): one surface per body, parts of one .pvd.
    for (std::size_t b = 0; b < sim.bodies.size(); ++b) {
      const std::string file = fmt::format("body{}_{}.vtu", b, stem);
      atomically(dir / file, [&](const std::string& f) { write_body_vtu(f, sim.bodies[b]); });
      record.body_snapshots.push_back({sim.time, file, static_cast<int>(b)});
    }
    if (!sim.bodies.empty())
      atomically(dir / "bodies.pvd", [&](const std::string& f) { write_pvd(f, record.body_snapshots); });
  };
  const double start = omp_get_wtime();
  double last_checkpoint = start;
  auto checkpoint = [&]() {
    ScopedPhase timer(sim.timers, Phase::Output);
    series.flush();
    record.series_bytes = static_cast<std::int64_t>(fs::file_size(out / "series.csv"));
    record.max_abs_balance_error = result.max_abs_balance_error;
    record.final_balance_error = result.final_balance_error;
    record.scenario_state.clear();
    if (control.save_state) control.save_state(record.scenario_state);
    result.checkpoint = (out / checkpoint_name(record.checkpoints_written)).string();
    ++record.checkpoints_written;
    write_checkpoint(result.checkpoint, sim, record);
    last_checkpoint = omp_get_wtime();
  };

  if (!restart) {
    sample();
    if (vtk) snapshot();
    stop_if_diverged();
  }
  const SimulationParams& sp = sim.params.simulation;
  const std::int64_t first_step = sim.step_count;
  Progress progress(settings, control.steps, first_step);
  progress.start_at(sim.step_count - record.loop_first_step);
  for (std::int64_t s = sim.step_count - record.loop_first_step + 1; s <= control.steps; ++s) {
    try {
      sim.step();
    } catch (const DivergedError& e) {  // a step that cannot go on (no cell for a NaN position)
      sample();
      if (diverged.empty()) diverged = e.what();
      stop_if_diverged();
    }
    const bool last = s == control.steps;
    bool stop = false;
    if (control.observe) control.observe(sim);
    if (control.stop) stop = control.stop(sim, result.stop_reason);
    if (s % control.series_every == 0 || last || stop) sample();
    if (vtk && (s % control.vtk_every == 0 || last || stop)) snapshot();
    stop_if_diverged();  // before any checkpoint: a checkpoint never holds a diverged state
    // A checkpoint after a whole step (none after the last: the run is complete).
    const int signal = interrupt_signal();
    const bool due = signal != 0 || (sp.checkpoint_every_steps > 0 && s % sp.checkpoint_every_steps == 0) ||
                     (sp.checkpoint_every_s > 0.0 && omp_get_wtime() - last_checkpoint >= sp.checkpoint_every_s);
    if (due && !last && !stop) checkpoint();
    if (signal != 0 && !last && !stop) {
      result.interrupted_by = signal;
      result.stop_reason = fmt::format("interrupted by {} after step {}", signal_name(signal), sim.step_count);
      break;
    }
    progress.after_step(sim, s);
    if (stop) break;
  }
  progress.finish();
  series.flush();
  result.steps = sim.step_count - record.loop_first_step;
  result.session_steps = sim.step_count - first_step;
  result.wall_s = omp_get_wtime() - start;
  return result;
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
  j["threads"] = omp_get_max_threads();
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
